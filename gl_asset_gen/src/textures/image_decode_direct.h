// The direct image decoders of textures.cpp: 8-bit JPEG (libjpeg-turbo) and 8-bit-or-less PNG
// (libpng, through formats' level decoder) straight to RGBA8, without OpenImageIO. They decode
// the images glTF assets almost always hold in a fraction of the time and memory: OpenImageIO's
// module costs ~0.3 s to load and ~130 MB resident, and its float output 4x the texels' bytes.
// The values are those OpenImageIO gives for the same files (both use libjpeg-turbo's default
// islow DCT and fancy upsampling; PNG samples as stored, no gamma).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace verve::gl_asset_gen {

struct DirectImage {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4, straight alpha, rows top first
    std::string error;               // non-empty: the image is invalid (the message says why)
};

// nullopt when the direct decoders do not handle the image (16-bit PNG, CMYK or YCCK JPEG, an edge
// over 65536): the caller uses OpenImageIO. `png` selects the decoder.
std::optional<DirectImage> decode_direct(const std::vector<std::uint8_t>& bytes, bool png);

}  // namespace verve::gl_asset_gen
