// From input layouts to cube maps: equirectangular (2:1) panoramas, face strips and crosses.
//
// Equirectangular convention: u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi, with u, v in
// [0, 1] across the image, v = 0 the top row (+Y, up); the image centre looks down -Z.
//
// Cube layouts (face size n):
//   strip 6n x n or n x 6n: the faces in GL order (+X, -X, +Y, -Y, +Z, -Z), each oriented as
//     stored in a .venv (see cube.h).
//   horizontal cross 4n x 3n:      .  +Y  .   .      vertical cross 3n x 4n:   .  +Y  .
//                                 -X  +Z  +X  -Z                              -X  +Z  +X
//                                  .  -Y  .   .                                .  -Y  .
//                                                                              .  -Z  .
//     every face as in GL except -Z of the vertical cross, which is turned by 180 degrees (so the
//     cross folds into a cube along shared edges).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "verve/gen_demo_hdr/cube.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

enum class Layout { Equirect, StripHorizontal, StripVertical, CrossHorizontal, CrossVertical };
std::string_view layout_name(Layout l);

// The layout of an image from its shape: 6:1 / 1:6 strips, 4:3 / 3:4 crosses, and otherwise an
// equirect (2:1 expected; any other shape is stretched over the sphere and the pipeline warns).
// nullopt only for an empty image.
std::optional<Layout> detect_layout(std::uint32_t width, std::uint32_t height);

// The unit direction through equirect coordinates (u, v) and back.
Vec3 equirect_direction(float u, float v);
void direction_to_equirect(const Vec3& d, float& u, float& v);

// Exact integral of a piecewise-constant equirect image over the sphere (per channel).
std::array<double, 3> equirect_integral(const Image& image);

// The equirect at half its width and height (both even): each texel the mean of a 2 x 2 block,
// its two rows weighted by their solid angles, so the integral over the sphere is kept (up to float
// rounding). Multi-threaded over rows; the result does not depend on the thread count.
Image halve_equirect(const Image& image);

// Halves an equirect (halve_equirect) while it is at least 16 x `size` wide (a cube face of `size`
// then sees at least 5 input texels per texel at its centre), i.e. down to 8-16 x `size`: an 8k
// equirect becomes 4k for a 512^2 source cube, so the cube's k x k lookups (below) are 4 x 4 instead
// of 8 x 8 and a large input costs one pass over its texels plus a 4k resample. (Down to 4 x `size`,
// 2 x 2 lookups, lost 0.7% of a 0.53-degree sun's energy in the resampling of an 8k input: 0.03%
// at 8 x.) nullopt when nothing is to be halved (the input is used as it is).
std::optional<Image> reduce_equirect_for(const Image& image, std::uint32_t size);

// Resamples an equirect image into a cube of face size `size`: each cube texel is the
// solid-angle-weighted mean of k x k bilinear lookups (wrapping in u, clamped in v), with
// k = clamp(ceil(density x input texels per output texel), 1, 8). Multi-threaded (TBB), each texel
// computed by one task: the result does not depend on the thread count.
CubeMap equirect_to_cube(const Image& image, std::uint32_t size, float density = 1.5f);

// Rearranges a strip or cross image into a cube (exact, no resampling). `layout` must not be
// Equirect and the image must have that layout's shape.
CubeMap layout_to_cube(const Image& image, Layout layout);

}  // namespace verve::ibl
