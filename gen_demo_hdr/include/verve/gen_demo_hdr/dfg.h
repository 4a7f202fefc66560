// The split-sum DFG table (Karis 2013, "Real Shading in Unreal Engine 4", the second sum):
//   specular = prefiltered(r, R) * (F0 * A(n.v, r) + B(n.v, r))
//   A = 1/N sum (1 - Fc) G_vis,  B = 1/N sum Fc G_vis,  Fc = (1 - v.h)^5,
//   G_vis = G(l, v) (v.h) / ((n.h)(n.v)),  G = Smith-Schlick with k = alpha / 2 (Karis 2013),
// h sampled from GGX (ggx.h), alpha = r^2.
// Texel (x, y) of a size x size table holds (A, B) for n.v = (x + 0.5) / size (columns) and
// perceptual roughness r = (y + 0.5) / size (rows), so a shader samples it with bilinear filtering
// at (n.v, r) directly.
//
// Why the .venv stores it: the WebGL2 runtime would otherwise need a render-to-texture pass (or
// an analytic fit with a few percent error at grazing angles) before its first frame; 64 x 64 RG16F
// is 16 KiB, well under 1% of a 256^2 environment.
#pragma once

#include <cstdint>
#include <vector>

namespace verve::ibl {

inline constexpr std::uint32_t kDfgSize = 64;
inline constexpr std::uint32_t kDfgSamples = 128;

// size * size (A, B) pairs, rows of constant roughness; multi-threaded, deterministic.
std::vector<float> compute_dfg(std::uint32_t size, std::uint32_t samples);

}  // namespace verve::ibl
