// Submesh merging (see submesh_merge.h).
#include "verve/gl_asset_gen/geometry/submesh_merge.h"

#include <algorithm>
#include <unordered_map>

namespace verve::gl_asset_gen {

MergeKey merge_key(const Geometry& g, std::uint32_t material, const Slots& textures, const MergeBlockers& blockers) {
    MergeKey key;
    key.mergeable = !blockers.instanced && !blockers.blended && !blockers.keep_submeshes && g.targets.empty();
    key.material = material;
    key.textures = textures;
    const std::vector<float>* streams[] = {&g.position, &g.normal, &g.tangent, &g.uv0, &g.uv1, &g.color};
    for (std::uint32_t a = 0; a < 6; ++a)
        if (!streams[a]->empty()) key.streams |= 1u << a;
    return key;
}

namespace {

struct MergeKeyHash {
    std::size_t operator()(const MergeKey& k) const {
        std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a over the fields
        const auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 0x100000001b3ull; };
        mix(k.mergeable);
        mix(k.material);
        for (std::int32_t t : k.textures) mix(static_cast<std::uint32_t>(t));
        mix(k.streams);
        return static_cast<std::size_t>(h);
    }
};

// The groups of one key, in the order they were opened, with the vertices each has left: the
// first group with room for a part in O(log groups) (a max tree over what each group has left;
// unopened leaves -1, so they never have room).
class FirstFitGroups {
  public:
    explicit FirstFitGroups(std::size_t capacity) {
        while (leaves_ < capacity) leaves_ *= 2;
        room_.assign(2 * leaves_, -1);
    }
    static constexpr std::size_t kNone = SIZE_MAX;
    // The first opened group with at least `need` vertices of room, or kNone.
    std::size_t first_with_room(std::int64_t need) const {
        if (room_[1] < need) return kNone;
        std::size_t k = 1;
        while (k < leaves_) k = room_[2 * k] >= need ? 2 * k : 2 * k + 1;
        return k - leaves_;
    }
    void set_room(std::size_t group, std::int64_t room) {
        std::size_t k = group + leaves_;
        room_[k] = room;
        for (k /= 2; k >= 1; k /= 2) room_[k] = std::max(room_[2 * k], room_[2 * k + 1]);
    }
    std::vector<std::size_t> groups;  // the index in the whole list of each group of this key

  private:
    std::size_t leaves_ = 1;
    std::vector<std::int64_t> room_;
};

}  // namespace

std::vector<std::vector<std::size_t>> merge_groups(const std::vector<MergeKey>& keys,
                                                   const std::vector<std::uint32_t>& vertex_counts,
                                                   std::uint32_t max_vertices) {
    // Each mergeable key's parts; a key's groups can be no more than its parts.
    std::unordered_map<MergeKey, std::size_t, MergeKeyHash> key_index;
    std::vector<std::size_t> key_of(keys.size(), FirstFitGroups::kNone), parts_of_key;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (!keys[i].mergeable) continue;
        const auto [it, fresh] = key_index.try_emplace(keys[i], parts_of_key.size());
        if (fresh) parts_of_key.push_back(0);
        key_of[i] = it->second;
        ++parts_of_key[it->second];
    }
    std::vector<FirstFitGroups> fits;
    for (std::size_t n : parts_of_key) fits.emplace_back(n);

    std::vector<std::vector<std::size_t>> groups;
    std::vector<std::int64_t> room;  // of each group: max_vertices minus its vertices
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const std::int64_t need = vertex_counts[i];
        std::size_t joined = groups.size();
        FirstFitGroups* fit = key_of[i] == FirstFitGroups::kNone ? nullptr : &fits[key_of[i]];
        std::size_t slot = fit ? fit->first_with_room(need) : FirstFitGroups::kNone;
        if (slot != FirstFitGroups::kNone) joined = fit->groups[slot];
        if (joined == groups.size()) {
            groups.emplace_back();
            room.push_back(std::int64_t{max_vertices});
            if (fit) {
                slot = fit->groups.size();
                fit->groups.push_back(joined);
            }
        }
        groups[joined].push_back(i);
        room[joined] -= need;
        if (fit) fit->set_room(slot, room[joined]);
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

std::vector<NodeGroups> plan_merged_nodes(const std::vector<MergeKey>& keys,
                                          const std::vector<std::uint32_t>& vertex_counts,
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
