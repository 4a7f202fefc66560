// The split-sum DFG table a .venv stores (DFGL): formats/dfg.h defines the integral (the
// height-correlated Smith G2 of the runtime's direct BRDF) for gen_demo_hdr and the runtime alike;
// this only computes its rows in parallel. Texel (x, y) of a size x size table holds (scale, bias)
// for n.v = (x + 0.5) / size and perceptual roughness r = (y + 0.5) / size.
//
// Why the .venv stores it: the WebGL2 runtime would otherwise need a render-to-texture pass (or
// an analytic fit with a few percent error at grazing angles) before its first frame; 64 x 64 RG16F
// is 16 KiB, well under 1% of a 256^2 environment.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/formats/dfg.h"

namespace verve::ibl {

inline constexpr std::uint32_t kDfgSize = dfg::kTableSize;
inline constexpr std::uint32_t kDfgSamples = dfg::kTableSamples;

// size * size (scale, bias) pairs, rows of constant roughness (dfg::table's layout and values),
// the rows spread over TBB tasks; deterministic.
std::vector<float> compute_dfg(std::uint32_t size, std::uint32_t samples);

}  // namespace verve::ibl
