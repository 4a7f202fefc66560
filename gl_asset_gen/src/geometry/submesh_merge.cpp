// Submesh merging (see submesh_merge.h).
#include "verve/gl_asset_gen/geometry/submesh_merge.h"

#include <algorithm>

namespace verve::gl_asset_gen {

MergeKey merge_key(const Geometry& g, std::uint32_t material, bool blended, const std::array<std::int32_t, 5>& textures,
                   bool instanced) {
    MergeKey key;
    key.mergeable = !instanced && !blended && g.targets.empty();
    key.material = material;
    key.textures = textures;
    const std::vector<float>* streams[] = {&g.position, &g.normal, &g.tangent, &g.uv0, &g.uv1, &g.color};
    for (std::uint32_t a = 0; a < 6; ++a)
        if (!streams[a]->empty()) key.streams |= 1u << a;
    return key;
}

std::vector<std::vector<std::size_t>> merge_groups(const std::vector<MergeKey>& keys,
                                                   const std::vector<std::uint32_t>& vertex_counts,
                                                   std::uint32_t max_vertices) {
    std::vector<std::vector<std::size_t>> groups;
    std::vector<std::uint64_t> totals;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        std::size_t joined = groups.size();
        if (keys[i].mergeable) {
            for (std::size_t g = 0; g < groups.size(); ++g) {
                const MergeKey& first = keys[groups[g].front()];
                if (first.mergeable && first == keys[i] && totals[g] + vertex_counts[i] <= max_vertices) {
                    joined = g;
                    break;
                }
            }
        }
        if (joined == groups.size()) {
            groups.emplace_back();
            totals.push_back(0);
        }
        groups[joined].push_back(i);
        totals[joined] += vertex_counts[i];
    }
    return groups;
}

void append_geometry(Geometry& into, const Geometry& part) {
    const std::uint32_t base = into.vertex_count;
    auto add = [](std::vector<float>& to, const std::vector<float>& from) {
        to.insert(to.end(), from.begin(), from.end());
    };
    add(into.position, part.position);
    add(into.normal, part.normal);
    add(into.tangent, part.tangent);
    add(into.uv0, part.uv0);
    add(into.uv1, part.uv1);
    add(into.color, part.color);
    // No reserve of the exact new size: it would defeat the vector's doubling, so that merging
    // thousands of small parts recopied the indices gathered so far on every append.
    for (std::uint32_t i : part.indices) into.indices.push_back(base + i);
    into.vertex_count += part.vertex_count;
}

std::vector<NodeGroups> plan_nodes(const std::vector<MergeKey>& keys, const std::vector<std::uint32_t>& vertex_counts,
                                   const std::vector<std::size_t>& part_node, const std::vector<bool>& apart,
                                   std::size_t node_count, std::uint32_t max_vertices) {
    // Pools of parts that may group together: each node's apart parts, and all the others.
    std::vector<std::vector<std::size_t>> pools(node_count + 1);
    for (std::size_t i = 0; i < keys.size(); ++i) pools[apart[i] ? part_node[i] : node_count].push_back(i);
    std::vector<std::vector<std::size_t>> groups;  // every group, part indices of the whole list
    for (const auto& pool : pools) {
        std::vector<MergeKey> k;
        std::vector<std::uint32_t> counts;
        for (std::size_t i : pool) {
            k.push_back(keys[i]);
            counts.push_back(vertex_counts[i]);
        }
        for (auto& group : merge_groups(k, counts, max_vertices)) {
            for (std::size_t& i : group) i = pool[i];
            groups.push_back(std::move(group));
        }
    }
    std::sort(groups.begin(), groups.end());  // by first part: each group's parts are increasing
    std::vector<NodeGroups> own(node_count);
    NodeGroups combined;
    std::size_t combined_after = 0;
    for (auto& group : groups) {
        const std::size_t n = part_node[group.front()];
        const bool one_node = part_node[group.back()] == n;  // parts in order, nodes non-decreasing
        if (!one_node && combined.groups.empty()) combined_after = n;
        (one_node ? own[n] : combined).groups.push_back(std::move(group));
    }
    std::vector<NodeGroups> nodes;
    for (std::size_t n = 0; n < own.size(); ++n) {
        own[n].source = n;
        if (!own[n].groups.empty()) nodes.push_back(std::move(own[n]));
        if (n == combined_after && !combined.groups.empty()) nodes.push_back(std::move(combined));
    }
    return nodes;
}

}  // namespace verve::gl_asset_gen
