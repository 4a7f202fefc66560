// The split-sum DFG table a .venv stores (DFGL): formats/dfg.h defines the integral (the
// height-correlated Smith G2 of the runtime's direct BRDF) for gen_demo_hdr and the runtime alike.
// It does not depend on the input, so it is integrated once at build time (dfg_table_gen.cpp,
// dfg::table(kDfgSize, kDfgSamples)) and embedded as RG16F: integrating it in every run cost ~0.012 s
// of CPU, an eighth of a fast build. Texel (x, y) of the size x size table holds (scale, bias) for
// n.v = (x + 0.5) / size and perceptual roughness r = (y + 0.5) / size.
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

// kDfgSize^2 (scale, bias) pairs as halves, rows of constant roughness: float_to_half of
// dfg::table(kDfgSize, kDfgSamples), bit for bit (tests/gen_demo_hdr checks it).
const std::vector<std::uint16_t>& stored_dfg_texels();

}  // namespace verve::ibl
