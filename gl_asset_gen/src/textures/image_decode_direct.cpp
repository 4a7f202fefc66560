// Direct JPEG and PNG decoding (image_decode_direct.h). libjpeg reports errors by longjmp: the
// functions that call setjmp hold only trivially destructible locals and write into buffers their
// caller owns, so a longjmp skips no destructor.
#include "image_decode_direct.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <jpeglib.h>

#include "verve/formats/texture_codec.h"

namespace verve::gl_asset_gen {
namespace {

constexpr std::uint32_t kMaxEdge = 65536;

struct JpegError {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

void jpeg_fail(j_common_ptr cinfo) {
    auto* e = reinterpret_cast<JpegError*>(cinfo->err);
    (*cinfo->err->format_message)(cinfo, e->message);
    std::longjmp(e->jump, 1);
}
void jpeg_quiet(j_common_ptr, int) {}  // warnings (corrupt-data recoveries) change nothing we return

struct Jpeg {
    jpeg_decompress_struct cinfo;
    JpegError error;
};

// 0: header read, `w`, `h` set; 1: error; 2: a colour space the direct path leaves to OpenImageIO.
int jpeg_header(Jpeg* j, const std::uint8_t* data, std::size_t size, std::uint32_t* w, std::uint32_t* h) {
    if (setjmp(j->error.jump)) return 1;
    jpeg_mem_src(&j->cinfo, data, static_cast<unsigned long>(size));
    jpeg_read_header(&j->cinfo, TRUE);
    const J_COLOR_SPACE cs = j->cinfo.jpeg_color_space;
    if (cs != JCS_GRAYSCALE && cs != JCS_YCbCr && cs != JCS_RGB) return 2;
    j->cinfo.out_color_space = JCS_EXT_RGBA;  // grey and colour alike, alpha 255
    jpeg_start_decompress(&j->cinfo);
    *w = j->cinfo.output_width;
    *h = j->cinfo.output_height;
    return 0;
}

int jpeg_pixels(Jpeg* j, std::uint8_t* out) {
    if (setjmp(j->error.jump)) return 1;
    const std::size_t stride = std::size_t{j->cinfo.output_width} * 4;
    while (j->cinfo.output_scanline < j->cinfo.output_height) {
        JSAMPROW row = out + std::size_t{j->cinfo.output_scanline} * stride;
        jpeg_read_scanlines(&j->cinfo, &row, 1);
    }
    jpeg_finish_decompress(&j->cinfo);
    return 0;
}

std::optional<DirectImage> decode_jpeg(const std::vector<std::uint8_t>& bytes) {
    Jpeg j;
    j.cinfo.err = jpeg_std_error(&j.error.manager);
    j.error.manager.error_exit = jpeg_fail;
    j.error.manager.emit_message = jpeg_quiet;
    j.error.message[0] = '\0';
    jpeg_create_decompress(&j.cinfo);
    DirectImage image;
    const int header = jpeg_header(&j, bytes.data(), bytes.size(), &image.width, &image.height);
    if (header == 2 || (header == 0 && (image.width > kMaxEdge || image.height > kMaxEdge))) {
        jpeg_destroy_decompress(&j.cinfo);
        return std::nullopt;
    }
    // Huffman-coded scans spend at least one bit per 8x8 block of the first component (its DC
    // code, even in a progressive file's first scan): fewer bytes cannot be the declared image, and
    // are refused before its w x h x 4 texels are allocated (arithmetic coding has no such bound).
    const std::uint64_t blocks = (std::uint64_t{image.width} + 7) / 8 * ((std::uint64_t{image.height} + 7) / 8);
    if (header == 0 && !j.cinfo.arith_code && std::uint64_t{bytes.size()} * 8 < blocks) {
        image.error = "the JPEG's " + std::to_string(bytes.size()) + " bytes cannot hold a " +
                      std::to_string(image.width) + "x" + std::to_string(image.height) + " image (at least " +
                      std::to_string((blocks + 7) / 8) + " bytes of Huffman data, a bit per 8x8 block)";
        jpeg_destroy_decompress(&j.cinfo);
        return image;
    }
    if (header == 0) {
        image.rgba.resize(std::size_t{image.width} * image.height * 4);
        if (jpeg_pixels(&j, image.rgba.data()) != 0) image.rgba.clear();
    }
    if (image.rgba.empty()) image.error = std::string("the JPEG data do not decode: ") + j.error.message;
    jpeg_destroy_decompress(&j.cinfo);
    return image;
}

std::uint32_t big_endian(const std::uint8_t* p) {
    return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

std::optional<DirectImage> decode_png(const std::vector<std::uint8_t>& bytes) {
    if (bytes.size() < 33) return std::nullopt;  // OpenImageIO's message for a broken file
    DirectImage image;
    image.width = big_endian(&bytes[16]);
    image.height = big_endian(&bytes[20]);
    const int depth = bytes[24];
    if (depth > 8 || image.width == 0 || image.height == 0 || image.width > kMaxEdge || image.height > kMaxEdge)
        return std::nullopt;  // 16-bit: OpenImageIO keeps every bit for the mip filter
    auto rgba = vmesh::decode_level(vmesh::ImageFormat::Png, bytes, image.width, image.height);
    if (!rgba) {
        image.error = rgba.error().message;
        return image;
    }
    image.rgba = std::move(*rgba);
    return image;
}

}  // namespace

std::optional<DirectImage> decode_direct(const std::vector<std::uint8_t>& bytes, bool png) {
    return png ? decode_png(bytes) : decode_jpeg(bytes);
}

}  // namespace verve::gl_asset_gen
