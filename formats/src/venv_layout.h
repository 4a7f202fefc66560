// Chunk tags and order of .venv (docs/formats/venv.md). Private to formats/ and its tests.
#pragma once

#include <array>

#include "chunk_rules.h"
#include "verve/formats/venv.h"

namespace verve::venv {

inline constexpr fmt::FourCC kEnvh = fmt::fourcc("ENVH"), kLvls = fmt::fourcc("LVLS"), kSpec = fmt::fourcc("SPEC"),
                             kShir = fmt::fourcc("SHIR"), kDfgl = fmt::fourcc("DFGL");
inline constexpr std::array<fmt::ChunkRule, 5> kRules{{
    {kEnvh, true}, {kLvls, true}, {kSpec, true}, {kShir, true}, {kDfgl, false}}};

}  // namespace verve::venv
