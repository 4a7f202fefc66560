// The split-sum DFG table (Karis 2013, "Real Shading in Unreal Engine 4"): for N.V and perceptual
// roughness r, the GGX specular reflectance of a white environment is F0 * scale + bias, with
//   scale = E[(1 - Fc) G_vis], bias = E[Fc G_vis],  Fc = (1 - V.H)^5,
// G_vis = G2 * V.H / (N.H * N.V) for the height-correlated Smith G2 (Heitz 2014, eq. 99) and
// alpha = r^2, the expectation over GGX-distributed half vectors.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace verve::runtime {

// A size x size table, texel (x, y) at index x + size * y holding (scale, bias), x = N.V and
// y = r sampled at texel centres ((i + 0.5) / size), like venv's DFGL. Deterministic:
// `samples` Hammersley points per texel. Not thread-safe only in the sense of plain data.
std::vector<std::array<float, 2>> make_dfg_table(std::uint32_t size, std::uint32_t samples);

// One entry of the same integral (for tests and the CPU reference).
std::array<float, 2> integrate_dfg(float n_dot_v, float roughness, std::uint32_t samples);

}  // namespace verve::runtime
