// The mip filter of .vmesh textures (docs/formats/vmesh.md, "Mip levels"): shared by gl_asset_gen,
// which bakes levels, and the reader, which regenerates the levels a file does not store, so
// that both compute the same texels.
//
// Level l + 1 (max(1, w >> 1) x max(1, h >> 1)) is an exact-coverage box filter of level l:
// destination texel i covers source [i * s / d, (i + 1) * s / d) along each axis and each source
// texel weighs its overlap, so odd sizes keep every texel. Filtering happens in the texture's
// working space: linear light for sRGB colour (IEC 61966-2-1), unit vectors 2c - 1 for normal
// maps (renormalised after filtering), the values themselves otherwise; alpha is always linear.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace verve::vmesh {

enum class MipFilter : std::uint8_t { Linear, Srgb, UnitVector };

// IEC 61966-2-1 sRGB transfer functions on [0, 1].
float srgb_to_linear(float c);
float linear_to_srgb(float c);

// Rounds [0, 1] (clamped) to 8 bits: round(255 c).
std::uint8_t quantize_unorm8(float v);

// Exact-coverage box weights from `src` texels to `dst` texels along one axis.
struct BoxTap {
    std::uint32_t src;
    float weight;
};
std::vector<std::vector<BoxTap>> box_taps(std::uint32_t src, std::uint32_t dst);

// Working-space texels (4 floats per texel, RGB in the filter's space, alpha as is) back to RGBA8:
// sRGB encoded, or normalised and mapped to 0.5 v + 0.5 ((0, 0, 1) where the length is ~0).
void encode_working_row(const float* working, std::size_t texels, MipFilter filter, std::uint8_t* out);

// Level l + 1 of an RGBA8 level l of `width` x `height` texels (at least 2 texels). Memory: one
// output level plus a few rows of floats, whatever the size (a 16384^2 level needs no 4 GiB of
// floats). Deterministic; single-threaded.
std::vector<std::uint8_t> next_mip_level(std::span<const std::uint8_t> level, std::uint32_t width, std::uint32_t height,
                                         MipFilter filter);

}  // namespace verve::vmesh
