// The split-sum DFG table (Karis 2013, "Real Shading in Unreal Engine 4"): for N.V and perceptual
// roughness r, the GGX specular reflectance of a white environment is F0 * scale + bias. The
// integral is defined once, in formats/dfg.h (height-correlated Smith G2, as the direct BRDF),
// for gen_demo_hdr's stored table and this fallback alike: a scene renders the same whether its
// .venv carries a DFGL table or not (the fallback uses dfg::kTableSize and dfg::kTableSamples).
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
