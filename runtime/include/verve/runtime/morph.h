// Morph-target weights per draw: up to kMaxMorphInfluences (8) active influences, as in verve.gl.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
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

// One weight per record of the mesh's target table from `morph:<i>`-style addressing: each pair
// names a target by its name (every record of that name: the same glTF target placed by several
// nodes) or by its record index, and sets its weight; unnamed records keep their default weight.
// Returns false with `error` set when a key matches no record.
bool named_morph_weights(const vmesh::Mesh& mesh, const std::vector<std::pair<std::string, float>>& named,
                         std::vector<float>& weights, std::string& error);

}  // namespace verve::runtime
