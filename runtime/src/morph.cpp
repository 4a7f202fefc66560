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

bool named_morph_weights(const vmesh::Mesh& mesh, const std::vector<std::pair<std::string, float>>& named,
                         std::vector<float>& weights, std::string& error) {
    const auto& targets = mesh.morph.targets;
    weights.resize(targets.size());
    for (std::size_t t = 0; t < targets.size(); ++t) weights[t] = targets[t].default_weight;
    for (const auto& [key, w] : named) {
        bool found = false;
        for (std::size_t t = 0; t < targets.size(); ++t) {
            if (targets[t].name == key) {
                weights[t] = w;
                found = true;
            }
        }
        if (!found && !key.empty() && key.find_first_not_of("0123456789") == std::string::npos && key.size() < 10) {
            const std::size_t index = std::stoul(key);
            if (index < targets.size()) {
                weights[index] = w;
                found = true;
            }
        }
        if (!found) {
            error = "no morph target is named or numbered '" + key + "' (the mesh has " +
                    std::to_string(targets.size()) + " targets)";
            return false;
        }
    }
    return true;
}

}  // namespace verve::runtime
