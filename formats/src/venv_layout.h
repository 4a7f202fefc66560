// Chunk tags and order of .venv (docs/formats/venv.md). Private to formats/ and its tests.
#pragma once

#include <array>

#include "chunk_rules.h"
#include "verve/formats/venv.h"

namespace verve::venv {

inline constexpr fmt::FourCC kEnvh = fmt::fourcc("ENVH"), kEnvx = fmt::fourcc("ENVX"), kLvls = fmt::fourcc("LVLS"),
                             kSpec = fmt::fourcc("SPEC"), kShir = fmt::fourcc("SHIR"), kDfgl = fmt::fourcc("DFGL");
// ENVX is required in 1.2 files (read() checks it; the rules also serve 1.0 and 1.1).
inline constexpr std::array<fmt::ChunkRule, 6> kRules{
    {{kEnvh, true}, {kEnvx, false}, {kLvls, true}, {kSpec, true}, {kShir, true}, {kDfgl, false}}};

}  // namespace verve::venv
