// Morph-target weights per draw: up to kMaxMorphInfluences (8) active influences, as in verve.gl.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "verve/formats/vmesh.h"

namespace verve::runtime {

struct MorphInfluence {
    std::uint32_t target = 0;  // index within the submesh's targets (0 .. morph_target_count - 1)
    float weight = 0;
};

// The influences a draw of `submesh` applies: the weight of target t is weights[first + t] when
// given, else the target's default weight; zero weights are dropped; when more than 8 remain,
// the 8 largest |weight| are kept (ties: the lower target). Sorted by decreasing |weight|.
std::vector<MorphInfluence> active_influences(const vmesh::Mesh& mesh, const vmesh::Submesh& submesh,
                                              std::span<const float> weights);

}  // namespace verve::runtime
