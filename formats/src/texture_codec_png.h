// The PNG half of texture_codec.h's decode_level (texture_codec_png.cpp).
#pragma once

#include "verve/formats/texture_codec.h"

namespace verve::vmesh {

fmt::Result<std::vector<std::uint8_t>> decode_png_level(std::span<const std::uint8_t> bytes, std::uint32_t width,
                                                        std::uint32_t height);

}  // namespace verve::vmesh
