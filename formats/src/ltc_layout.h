// Chunk tags and order of ltc.bin (docs/formats/ltc.md). Private to formats/ and its tests.
#pragma once

#include <array>

#include "chunk_rules.h"
#include "verve/formats/ltc.h"

namespace verve::ltc {

inline constexpr fmt::FourCC kLtch = fmt::fourcc("LTCH"), kLtc1 = fmt::fourcc("LTC1"), kLtc2 = fmt::fourcc("LTC2"),
                             kLtcs = fmt::fourcc("LTCS");
inline constexpr std::array<fmt::ChunkRule, 4> kRules{{{kLtch, true}, {kLtc1, true}, {kLtc2, true}, {kLtcs, false}}};

}  // namespace verve::ltc
