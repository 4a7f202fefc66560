#include "verve/runtime/morph.h"

#include <algorithm>
#include <cmath>

#include "verve/runtime/shader_variant.h"

namespace verve::runtime {

std::vector<MorphInfluence> active_influences(const vmesh::Mesh& mesh, const vmesh::Submesh& s,
                                              std::span<const float> weights) {
    std::vector<MorphInfluence> active;
    for (std::uint32_t t = 0; t < s.morph_target_count; ++t) {
        const std::uint32_t global = s.morph_first_target + t;
        const float w = global < weights.size() ? weights[global] : mesh.morph.targets[global].default_weight;
        if (w != 0) active.push_back({t, w});
    }
    std::stable_sort(active.begin(), active.end(), [](const MorphInfluence& a, const MorphInfluence& b) {
        return std::abs(a.weight) > std::abs(b.weight);
    });
    if (active.size() > static_cast<std::size_t>(kMaxMorphInfluences)) active.resize(kMaxMorphInfluences);
    return active;
}

}  // namespace verve::runtime
