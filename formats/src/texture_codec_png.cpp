// PNG levels of .vmesh textures (texture_codec.h), with libpng's low-level API: the simplified
// png_image API would write gAMA/sRGB chunks and apply gamma on read, and vmesh stores values as is.
//
// libpng reports errors by longjmp. The functions that call setjmp hold only trivially
// destructible locals, and every buffer they write is allocated by their caller, so a longjmp
// skips no destructor and leaks nothing.
#include <array>
#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <string>

#include <png.h>

#include "texture_codec_png.h"

namespace verve::vmesh {
namespace {

struct PngMessage {
    char text[256] = {0};
};

void on_error(png_structp png, png_const_charp message) {
    auto* m = static_cast<PngMessage*>(png_get_error_ptr(png));
    std::snprintf(m->text, sizeof m->text, "%s", message);
    std::longjmp(png_jmpbuf(png), 1);
}
void on_warning(png_structp, png_const_charp) {}  // warnings change nothing we return

// --- decoding

struct ReadSource {
    const std::uint8_t* data;
    std::size_t size;
    std::size_t pos;
};

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
    auto* s = static_cast<ReadSource*>(png_get_io_ptr(png));
    if (n > s->size - s->pos) png_error(png, "the PNG data end early");
    std::memcpy(out, s->data + s->pos, n);
    s->pos += n;
}

// Decodes into `rows` (height pointers to width * 4 bytes). Returns 0, or 1 with `message` set and
// `*at` the input position libpng had reached.
int decode_rows(ReadSource* source, std::uint32_t width, std::uint32_t height, png_bytep* rows, PngMessage* message,
                std::size_t* at) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, message, on_error, on_warning);
    if (png == nullptr) return std::snprintf(message->text, sizeof message->text, "libpng is out of memory"), 1;
    png_infop info = png_create_info_struct(png);
    if (info == nullptr || setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        *at = source->pos;
        if (message->text[0] == '\0') std::snprintf(message->text, sizeof message->text, "libpng failed");
        return 1;
    }
    png_set_user_limits(png, width, height);
    png_set_chunk_malloc_max(png, 8u << 20);  // ancillary chunks: bounded, whatever they declare
    png_set_read_fn(png, source, read_bytes);
    png_read_info(png, info);
    if (png_get_image_width(png, info) != width || png_get_image_height(png, info) != height)
        png_error(png, "the PNG size is not the level's size");
    png_set_expand(png);  // palette -> RGB, grey < 8 bits -> 8, tRNS -> alpha
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != std::size_t{width} * 4) png_error(png, "unexpected PNG row size");
    png_read_image(png, rows);
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return 0;
}

// --- encoding

struct WriteSink {
    std::uint8_t* data = nullptr;
    std::size_t size = 0;
    std::size_t capacity = 0;
};

void write_bytes(png_structp png, png_bytep in, png_size_t n) {
    auto* s = static_cast<WriteSink*>(png_get_io_ptr(png));
    if (s->size + n > s->capacity) {
        const std::size_t capacity = std::max(s->capacity * 2, s->size + n + 4096);
        auto* grown = static_cast<std::uint8_t*>(std::realloc(s->data, capacity));
        if (grown == nullptr) png_error(png, "out of memory");
        s->data = grown;
        s->capacity = capacity;
    }
    std::memcpy(s->data + s->size, in, n);
    s->size += n;
}
void flush_bytes(png_structp) {}

int encode_rows(WriteSink* sink, std::uint32_t width, std::uint32_t height, bool alpha, png_bytep* rows,
                PngMessage* message) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, message, on_error, on_warning);
    if (png == nullptr) return std::snprintf(message->text, sizeof message->text, "libpng is out of memory"), 1;
    png_infop info = png_create_info_struct(png);
    if (info == nullptr || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return 1;
    }
    png_set_write_fn(png, sink, write_bytes, flush_bytes);
    png_set_compression_level(png, 6);
    png_set_IHDR(png, info, width, height, 8, alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (!alpha) png_set_filler(png, 0, PNG_FILLER_AFTER);  // rows stay RGBA; the filler byte is dropped
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return 0;
}

std::uint32_t big_endian(const std::uint8_t* p) {
    return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

// Deflate codes at most 258 bytes in a length/distance pair of at least 2 bits (RFC 1951):
// 1032 decompressed bytes per compressed byte is the format's best ratio.
constexpr std::uint64_t kDeflateMaxRatio = 1032;

// Before the w x h x 4 output is allocated: the chunks must lie inside the file and the IDAT
// bytes present must be able to hold the declared image at deflate's best ratio, so that a
// hostile header over a few bytes fails here (BadValue, at the first IDAT or the chunk that runs
// past the end) instead of allocating up to 1 GiB first. IHDR is at offset 8 (checked by the caller).
fmt::Result<bool> check_png_data(std::span<const std::uint8_t> bytes, std::uint32_t width, std::uint32_t height) {
    const std::uint32_t depth = bytes[24], colour = bytes[25];
    const std::uint32_t channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 3 ? 1 : colour == 4 ? 2 : 4;
    if (depth == 0 || depth > 16)
        return fmt::make_error(fmt::ErrorCode::BadValue, 24,
                               "the PNG bit depth " + std::to_string(depth) + " is invalid");
    // The smallest filtered image (non-interlaced; interlacing only adds filter bytes).
    const std::uint64_t row_bytes = (std::uint64_t{width} * channels * depth + 7) / 8;
    const std::uint64_t raw = std::uint64_t{height} * (1 + row_bytes);
    std::uint64_t idat = 0, first_idat = 0;
    std::size_t at = 8;
    while (at + 12 <= bytes.size()) {
        const std::uint64_t length = big_endian(bytes.data() + at);
        if (length > bytes.size() - at - 12)
            return fmt::make_error(fmt::ErrorCode::BadValue, at,
                                   "a PNG chunk declares " + std::to_string(length) + " bytes, " +
                                       std::to_string(bytes.size() - at - 12) + " are present");
        if (std::memcmp(bytes.data() + at + 4, "IDAT", 4) == 0) {
            if (idat == 0) first_idat = at;
            idat += length;
        }
        if (std::memcmp(bytes.data() + at + 4, "IEND", 4) == 0) break;
        at += 12 + length;
    }
    if (idat * kDeflateMaxRatio < raw)
        return fmt::make_error(fmt::ErrorCode::BadValue, first_idat,
                               "the PNG's " + std::to_string(idat) + " IDAT bytes cannot hold a " +
                                   std::to_string(width) + "x" + std::to_string(height) + " image (at least " +
                                   std::to_string((raw + kDeflateMaxRatio - 1) / kDeflateMaxRatio) +
                                   " at deflate's best ratio)");
    return true;
}

// The PNG signature and the IHDR chunk (at offset 8: its length and type, then width and height,
// big-endian, at bytes 16 and 20) of `bytes`: the size it declares, or BadValue at 0.
fmt::Result<std::array<std::uint32_t, 2>> png_header_size(std::span<const std::uint8_t> bytes) {
    static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() < 33 || std::memcmp(bytes.data(), kSignature, 8) != 0 ||
        std::memcmp(bytes.data() + 12, "IHDR", 4) != 0)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, "not a PNG file (signature or IHDR missing)");
    return std::array<std::uint32_t, 2>{big_endian(bytes.data() + 16), big_endian(bytes.data() + 20)};
}

}  // namespace

fmt::Result<std::vector<std::uint8_t>> encode_png(std::span<const std::uint8_t> rgba, std::uint32_t width,
                                                  std::uint32_t height) {
    if (width == 0 || height == 0 || width > kMaxPngEdge || height > kMaxPngEdge ||
        rgba.size() != std::size_t{width} * height * 4)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, "PNG level of an invalid size");
    bool alpha = false;
    for (std::size_t i = 3; i < rgba.size() && !alpha; i += 4) alpha = rgba[i] != 255;
    std::vector<png_bytep> rows(height);
    for (std::uint32_t y = 0; y < height; ++y)
        rows[y] = const_cast<png_bytep>(rgba.data() + std::size_t{y} * width * 4);  // libpng only reads them
    WriteSink sink;
    PngMessage message;
    const int status = encode_rows(&sink, width, height, alpha, rows.data(), &message);
    std::vector<std::uint8_t> out;
    if (status == 0) out.assign(sink.data, sink.data + sink.size);
    std::free(sink.data);
    if (status != 0)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, std::string("PNG encoding failed: ") + message.text);
    return out;
}

fmt::Result<std::vector<std::uint8_t>> decode_png_level(std::span<const std::uint8_t> bytes, std::uint32_t width,
                                                        std::uint32_t height) {
    // The signature and IHDR are checked here, so that the output is sized from the level, never
    // from what a hostile file declares.
    const auto size = png_header_size(bytes);
    if (!size) return size.error();
    if ((*size)[0] != width || (*size)[1] != height)
        return fmt::make_error(fmt::ErrorCode::BadValue, 16,
                               "the PNG is " + std::to_string(big_endian(bytes.data() + 16)) + "x" +
                                   std::to_string(big_endian(bytes.data() + 20)) + ", the level " +
                                   std::to_string(width) + "x" + std::to_string(height));
    if (auto plausible = check_png_data(bytes, width, height); !plausible) return plausible.error();
    std::vector<std::uint8_t> out(std::size_t{width} * height * 4);
    std::vector<png_bytep> rows(height);
    for (std::uint32_t y = 0; y < height; ++y) rows[y] = out.data() + std::size_t{y} * width * 4;
    ReadSource source{bytes.data(), bytes.size(), 0};
    PngMessage message;
    std::size_t at = 0;
    if (decode_rows(&source, width, height, rows.data(), &message, &at) != 0)
        return fmt::make_error(fmt::ErrorCode::BadValue, at, std::string("PNG data do not decode: ") + message.text);
    return out;
}

fmt::Result<DecodedImage> decode_png_file(std::span<const std::uint8_t> bytes) {
    const auto size = png_header_size(bytes);
    if (!size) return size.error();
    DecodedImage image;
    image.width = (*size)[0];
    image.height = (*size)[1];
    // The edge limit the writer has too: decode_png_level's own bound (enough compressed bytes for
    // the image) would still let a 1 GiB file ask for a terabyte.
    if (image.width == 0 || image.height == 0 || image.width > kMaxPngEdge || image.height > kMaxPngEdge)
        return fmt::make_error(fmt::ErrorCode::BadValue, 16,
                               "the PNG is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                   ", outside 1.." + std::to_string(kMaxPngEdge) + " per side");
    auto rgba = decode_png_level(bytes, image.width, image.height);
    if (!rgba) return rgba.error();
    image.rgba = std::move(*rgba);
    return image;
}

}  // namespace verve::vmesh
