// WebP levels of .vmesh textures (texture_codec.h), with libwebp, and the decode dispatcher.
#include <cstring>
#include <string>

#include <webp/decode.h>
#include <webp/encode.h>

#include "texture_codec_png.h"

namespace verve::vmesh {
namespace {

const char* status_name(VP8StatusCode s) {
    switch (s) {
        case VP8_STATUS_OK: return "ok";
        case VP8_STATUS_OUT_OF_MEMORY: return "out of memory";
        case VP8_STATUS_INVALID_PARAM: return "invalid parameter";
        case VP8_STATUS_BITSTREAM_ERROR: return "bitstream error";
        case VP8_STATUS_UNSUPPORTED_FEATURE: return "unsupported feature (animation?)";
        case VP8_STATUS_SUSPENDED: return "suspended";
        case VP8_STATUS_USER_ABORT: return "aborted";
        case VP8_STATUS_NOT_ENOUGH_DATA: return "the data end early";
    }
    return "unknown error";
}

const char* encoder_error(WebPEncodingError e) {
    switch (e) {
        case VP8_ENC_ERROR_OUT_OF_MEMORY:
        case VP8_ENC_ERROR_BITSTREAM_OUT_OF_MEMORY: return "out of memory";
        case VP8_ENC_ERROR_BAD_DIMENSION: return "bad dimension";
        case VP8_ENC_ERROR_PARTITION0_OVERFLOW:
        case VP8_ENC_ERROR_PARTITION_OVERFLOW: return "partition overflow";
        default: return "encoder error";
    }
}

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

// Before the w x h x 4 output is allocated: the RIFF file and each of its chunks must lie inside
// the bytes present, and a lossy frame's first partition inside its chunk, so that a truncated
// file behind a valid header fails here (BadValue, at the size field that overruns) instead of
// after allocating up to 1 GiB. (A WebP's size is not bounded by its texel count: a uniform image
// codes to a few bytes, so this is framing only; the edge limit bounds the rest.)
fmt::Result<bool> check_webp_framing(std::span<const std::uint8_t> bytes) {
    using fmt::ErrorCode;
    if (bytes.size() < 20 || std::memcmp(bytes.data(), "RIFF", 4) != 0 || std::memcmp(bytes.data() + 8, "WEBP", 4) != 0)
        return fmt::make_error(ErrorCode::BadValue, 0, "not a WebP file (no RIFF/WEBP header)");
    const std::uint64_t riff_end = std::uint64_t{le32(bytes.data() + 4)} + 8;
    if (riff_end > bytes.size())
        return fmt::make_error(ErrorCode::BadValue, 4,
                               "the WebP file declares " + std::to_string(riff_end) + " bytes, " +
                                   std::to_string(bytes.size()) + " are present");
    for (std::uint64_t at = 12; at + 8 <= riff_end;) {
        const std::uint64_t size = le32(bytes.data() + at + 4);
        if (at + 8 + size > riff_end)
            return fmt::make_error(ErrorCode::BadValue, at + 4,
                                   "a WebP chunk declares " + std::to_string(size) + " bytes, " +
                                       std::to_string(riff_end - at - 8) + " are present");
        if (std::memcmp(bytes.data() + at, "VP8 ", 4) == 0 && size >= 3) {
            const std::uint32_t tag = bytes[at + 8] | bytes[at + 9] << 8 | bytes[at + 10] << 16;
            const std::uint64_t first_partition = tag >> 5;
            if (10 + first_partition > size)
                return fmt::make_error(ErrorCode::BadValue, at + 8,
                                       "the VP8 frame's first partition (" + std::to_string(first_partition) +
                                           " bytes) runs past its chunk");
        }
        at += 8 + size + (size & 1);  // chunks are padded to even sizes
    }
    return true;
}

}  // namespace

fmt::Result<std::vector<std::uint8_t>> encode_webp(std::span<const std::uint8_t> rgba, std::uint32_t width,
                                                   std::uint32_t height, const WebpSettings& settings) {
    using fmt::ErrorCode;
    if (width == 0 || height == 0 || width > kWebpMaxEdge || height > kWebpMaxEdge ||
        rgba.size() != std::size_t{width} * height * 4)
        return fmt::make_error(ErrorCode::BadValue, 0,
                               "WebP level of size " + std::to_string(width) + "x" + std::to_string(height) +
                                   " (WebP edges are 1.." + std::to_string(kWebpMaxEdge) + ")");
    WebPConfig config;
    if (!WebPConfigInit(&config)) return fmt::make_error(ErrorCode::BadValue, 0, "libwebp version mismatch");
    config.lossless = settings.lossless ? 1 : 0;
    config.quality = static_cast<float>(settings.quality);
    config.method = settings.method;
    config.exact = 1;            // keep RGB under alpha = 0 (bilinear filtering reads it)
    config.alpha_quality = 100;  // alpha lossless: MASK cut-offs and BLEND coverage stay exact
    config.use_sharp_yuv = 1;    // sharper chroma edges at the same size (higher RGB PSNR)
    config.thread_level = 0;     // parallelism is across textures; one thread keeps it simple
    if (!WebPValidateConfig(&config)) return fmt::make_error(ErrorCode::BadValue, 0, "invalid WebP settings");
    bool alpha = false;
    for (std::size_t i = 3; i < rgba.size() && !alpha; i += 4) alpha = rgba[i] != 255;

    WebPPicture picture;
    if (!WebPPictureInit(&picture)) return fmt::make_error(ErrorCode::BadValue, 0, "libwebp version mismatch");
    picture.width = static_cast<int>(width);
    picture.height = static_cast<int>(height);
    picture.use_argb = settings.lossless ? 1 : 0;
    const int stride = static_cast<int>(width * 4);
    bool imported = false;
    if (alpha) {
        imported = WebPPictureImportRGBA(&picture, rgba.data(), stride) != 0;
    } else {
        imported = WebPPictureImportRGBX(&picture, rgba.data(), stride) != 0;  // no alpha plane at all
    }
    if (!imported) {
        WebPPictureFree(&picture);
        return fmt::make_error(ErrorCode::BadValue, 0, "libwebp cannot import the texels (out of memory)");
    }
    WebPMemoryWriter writer;
    WebPMemoryWriterInit(&writer);
    picture.writer = WebPMemoryWrite;
    picture.custom_ptr = &writer;
    const bool ok = WebPEncode(&config, &picture) != 0;
    const WebPEncodingError error = picture.error_code;
    WebPPictureFree(&picture);
    std::vector<std::uint8_t> out;
    if (ok) out.assign(writer.mem, writer.mem + writer.size);
    WebPMemoryWriterClear(&writer);
    if (!ok)
        return fmt::make_error(ErrorCode::BadValue, 0, std::string("WebP encoding failed: ") + encoder_error(error));
    return out;
}

static fmt::Result<std::vector<std::uint8_t>> decode_webp_level(std::span<const std::uint8_t> bytes,
                                                                std::uint32_t width, std::uint32_t height) {
    using fmt::ErrorCode;
    WebPDecoderConfig config;
    if (!WebPInitDecoderConfig(&config)) return fmt::make_error(ErrorCode::BadValue, 0, "libwebp version mismatch");
    VP8StatusCode status = WebPGetFeatures(bytes.data(), bytes.size(), &config.input);
    if (status != VP8_STATUS_OK)
        return fmt::make_error(ErrorCode::BadValue, 0,
                               std::string("WebP header does not decode: ") + status_name(status));
    if (config.input.has_animation)
        return fmt::make_error(ErrorCode::BadValue, 0, "animated WebP is not a texture level");
    if (static_cast<std::uint32_t>(config.input.width) != width ||
        static_cast<std::uint32_t>(config.input.height) != height)
        return fmt::make_error(ErrorCode::BadValue, 0,
                               "the WebP is " + std::to_string(config.input.width) + "x" +
                                   std::to_string(config.input.height) + ", the level " + std::to_string(width) + "x" +
                                   std::to_string(height));
    if (auto framed = check_webp_framing(bytes); !framed) return framed.error();
    std::vector<std::uint8_t> out(std::size_t{width} * height * 4);
    config.output.colorspace = MODE_RGBA;  // straight alpha, as stored
    config.output.is_external_memory = 1;
    config.output.u.RGBA.rgba = out.data();
    config.output.u.RGBA.stride = static_cast<int>(width * 4);
    config.output.u.RGBA.size = out.size();
    status = WebPDecode(bytes.data(), bytes.size(), &config);
    WebPFreeDecBuffer(&config.output);
    if (status != VP8_STATUS_OK)
        return fmt::make_error(ErrorCode::BadValue, 0, std::string("WebP data do not decode: ") + status_name(status));
    return out;
}

bool webp_file_size(std::span<const std::uint8_t> bytes, std::uint32_t& width, std::uint32_t& height) {
    int w = 0, h = 0;
    if (!WebPGetInfo(bytes.data(), bytes.size(), &w, &h) || w <= 0 || h <= 0) return false;
    width = static_cast<std::uint32_t>(w);
    height = static_cast<std::uint32_t>(h);
    return true;
}

fmt::Result<DecodedImage> decode_webp_file(std::span<const std::uint8_t> bytes) {
    int w = 0, h = 0;
    if (!WebPGetInfo(bytes.data(), bytes.size(), &w, &h) || w <= 0 || h <= 0)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, "not a WebP file (its header does not decode)");
    DecodedImage image;
    image.width = static_cast<std::uint32_t>(w);
    image.height = static_cast<std::uint32_t>(h);
    auto rgba = decode_webp_level(bytes, image.width, image.height);
    if (!rgba) return rgba.error();
    image.rgba = std::move(*rgba);
    return image;
}

fmt::Result<std::vector<std::uint8_t>> decode_level(ImageFormat format, std::span<const std::uint8_t> bytes,
                                                    std::uint32_t width, std::uint32_t height) {
    return format == ImageFormat::Png ? decode_png_level(bytes, width, height)
                                      : decode_webp_level(bytes, width, height);
}

}  // namespace verve::vmesh
