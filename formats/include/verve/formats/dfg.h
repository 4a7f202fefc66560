// The split-sum DFG table, defined once for every producer and consumer of .venv (gen_demo_hdr
// stores it in DFGL, the runtime integrates the same table when a file carries none).
//
// Karis 2013, "Real Shading in Unreal Engine 4", the second sum of the split-sum approximation:
//   specular = prefiltered(r, R) * (F0 * scale(n.v, r) + bias(n.v, r)),
//   scale = E[(1 - Fc) G_vis],  bias = E[Fc G_vis],  Fc = (1 - v.h)^5,
//   G_vis = G2(l, v) (v.h) / ((n.h)(n.v)),
// the expectation over GGX half vectors h (pdf D(h) (n.h); Walter et al. 2007, eq. 35-36),
// alpha = r^2, with G2 the height-correlated Smith masking-shadowing of Heitz 2014
// ("Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT 3(2), eq. 99):
//   G2 = 1 / (1 + Lambda(v) + Lambda(l)),  Lambda(w) = (sqrt(1 + alpha^2 tan^2 theta_w) - 1) / 2,
// the same G as the runtime's direct-lighting BRDF (runtime/shaders/pbr.frag.glsl), so IBL and
// punctual lights agree. (Until venv 1.2's gen_demo_hdr, the stored table used Smith-Schlick
// with k = alpha / 2 while the runtime's fallback used this one.)
//
// Samples: the 2D Hammersley set ((i + 0.5) / N, radical inverse of i): deterministic, so a
// table depends only on (size, samples).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace verve::dfg {

// What gen_demo_hdr stores and what a runtime integrates in its place: 64 x 64 (RG16F, 16 KiB),
// 256 samples per texel. Against 2^14 samples the error is at most 0.03 (n.v = 0.15, r = 0.43) and
// 0.044 in the grazing column (tests/runtime/dfg_test.cpp): half-vector sampling converges slowly
// at grazing views; sampling the visible normals (Heitz 2018) would fix that.
inline constexpr std::uint32_t kTableSize = 64;
inline constexpr std::uint32_t kTableSamples = 256;

// (scale, bias) for n.v in (0, 1] and perceptual roughness r in [0, 1] (both clamped to
// [1e-4, 1] and [0, 1]; alpha is kept >= 1e-4 so the mirror limit stays finite).
std::array<double, 2> integrate(double n_dot_v, double roughness, std::uint32_t samples);

// Row y of a size x size table: (scale, bias) pairs for n.v = (x + 0.5) / size, x = 0..size-1,
// at r = (y + 0.5) / size, written to out[2 x] and out[2 x + 1]. Rows are independent, so a caller
// may compute them in parallel; the result does not depend on how.
void table_row(std::uint32_t size, std::uint32_t y, std::uint32_t samples, float* out);

// The whole table, row 0 (r = 0.5 / size) first: size * size * 2 floats, (scale, bias) per texel,
// the layout of venv's DFGL. Single-threaded.
std::vector<float> table(std::uint32_t size, std::uint32_t samples);

}  // namespace verve::dfg
