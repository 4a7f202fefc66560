// The image encodings of .vmesh texture levels (docs/formats/vmesh.md, "Texture encodings"):
// PNG and WebP files a browser decodes natively with createImageBitmap, and their decoders.
//
// Pixels are RGBA8, straight (unassociated) alpha, rows top first, 4 bytes per texel, values as
// stored: no transfer function, colour management or premultiplication is applied either way.
// Every function is thread-safe and deterministic (the same bytes for the same pixels and options).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "verve/formats/error.h"

namespace verve::vmesh {

// WebP's largest edge (RFC 9649: 14-bit dimensions); larger levels must be stored as PNG.
inline constexpr std::uint32_t kWebpMaxEdge = 16383;

// A PNG file (ISO/IEC 15948) of the texels: bit depth 8, colour type RGB when every alpha is 255,
// else RGBA; IHDR, IDAT and IEND only (no gAMA/sRGB/iCCP that would ask a decoder to convert).
// zlib level 6 with libpng's adaptive filters. Fails (BadValue) only on a size outside 1..kMaxPngEdge.
fmt::Result<std::vector<std::uint8_t>> encode_png(std::span<const std::uint8_t> rgba, std::uint32_t width,
                                                  std::uint32_t height);

struct WebpSettings {
    bool lossless = false;
    int quality = 80;  // lossy: 0..100 (libwebp's quality); lossless: effort 0..100
    int method = 4;    // libwebp's speed/size trade-off, 0 (fast) .. 6 (small)
};

// A WebP file of the texels (libwebp): lossy VP8 with sharp RGB->YUV conversion, or lossless VP8L.
// Alpha, when any texel has alpha < 255, is stored losslessly and the RGB under alpha = 0 is kept
// exactly (the texels are filtered by the GPU, so hidden colours still bleed into visible ones).
// Fails (BadValue) on an edge over kWebpMaxEdge or an encoder error.
fmt::Result<std::vector<std::uint8_t>> encode_webp(std::span<const std::uint8_t> rgba, std::uint32_t width,
                                                   std::uint32_t height, const WebpSettings& settings);

enum class ImageFormat : std::uint8_t { Png, Webp };

// Decodes one stored level that must be exactly `width` x `height` texels into RGBA8 (PNG: any
// bit depth and colour type, expanded; 16-bit samples keep their high byte). Errors are BadValue
// with `offset` relative to the first byte of `bytes` (0 when the library does not say where);
// never a crash on hostile input. The output is allocated only after the header has been checked.
fmt::Result<std::vector<std::uint8_t>> decode_level(ImageFormat format, std::span<const std::uint8_t> bytes,
                                                    std::uint32_t width, std::uint32_t height);

// A WebP file of any size up to kWebpMaxEdge (a glTF EXT_texture_webp source): its size and RGBA8
// texels (straight alpha; 255 where the file has none). Errors as decode_level's.
struct DecodedImage {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> rgba;
};
fmt::Result<DecodedImage> decode_webp_file(std::span<const std::uint8_t> bytes);

// A PNG file of any size up to kMaxPngEdge per side (a rendered preview, a golden image): its size,
// from the IHDR chunk, and RGBA8 texels. Errors as decode_level's (BadValue at the IHDR's width
// for a size outside 1..kMaxPngEdge, checked before anything is allocated).
inline constexpr std::uint32_t kMaxPngEdge = 16384;
fmt::Result<DecodedImage> decode_png_file(std::span<const std::uint8_t> bytes);

// The size a WebP file's header declares (libwebp's WebPGetInfo); false when it is no WebP.
bool webp_file_size(std::span<const std::uint8_t> bytes, std::uint32_t& width, std::uint32_t& height);

}  // namespace verve::vmesh
