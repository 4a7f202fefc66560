// A minimal PNG writer (8-bit RGBA, no filter, zlib-compressed): for textures gl_asset_gen
// computes itself (spec_gloss.cpp), which then go through the same decode path as the asset's own.
#pragma once

#include <cstdint>
#include <vector>

namespace verve::gl_asset_gen {

// The PNG file of `rgba` (width * height * 4 bytes, rows top first). Deterministic bytes.
std::vector<std::uint8_t> encode_png_rgba8(const std::vector<std::uint8_t>& rgba, std::uint32_t width,
                                           std::uint32_t height);

}  // namespace verve::gl_asset_gen
