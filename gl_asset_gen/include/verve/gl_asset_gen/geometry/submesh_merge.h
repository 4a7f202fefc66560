// Submesh merging: the primitives that would draw with the same state become one submesh (one
// SUBM + VENC record, one set of streams, one draw), as gltfpack merges them: within a node, and
// across the nodes that are not drawn instanced (their vertices are baked into world space anyway).
//
// Rules (docs/gl_asset_gen.md, "Submesh merging"): two submeshes merge when
//   - they have the same vmesh material and the same texture per slot (so the same variant bits),
//   - the same streams (position, normal, tangent, uv0, uv1, color present or absent alike),
//   - neither has morph targets (each target's weights and atlas range are per primitive),
//   - the material is not alpha-blended (BLEND: the renderer orders blended draws per submesh),
//   - the node is not drawn instanced (its vertices stay in mesh space; kept apart as issue 14 asks),
//   - and the merged vertex count stays at most 65535 (u16 indices, as each part had).
// A submesh merged from the parts of several nodes goes to one combined node (no name, the box of
// its submeshes), placed after the first node it takes a part of; a node left without submeshes is
// dropped, one that keeps some keeps its name and a box of what it keeps. Only small parts merge
// across nodes (measured on the corpus, docs/gl_asset_gen.md): a part of more than
// kCrossNodeVertices vertices, or a copy (the same accessors as a part of another node) of more
// than kSharedCopyVertices, merges only within its node. A large part gains little from the
// records saved and widens the merged submesh's position range; a copy is smaller stored once
// (vmesh 1.2 "Shared geometry", one 256-byte record each) than merged with its own coded bytes. --keep-nodes
// (Options::keep_nodes) merges only within each node, as gltfpack -kn. Skinned meshes are baked in
// the rest pose before (skin.h) and merge like any other. Merged geometry is the parts' streams
// back to back, in submesh order, their indices offset by the vertices before them: the same
// world-space triangles, each with its own vertices. Quantisation (geometry_encode.h) then runs on
// the merged submesh as on any other, over its whole range. --keep-submeshes
// (Options::keep_submeshes) keeps every primitive its own submesh.
//
// Cost: linear in the parts but for a log factor (a hash map of the keys, and a first-fit search
// tree over each key's groups), so that a scene of thousands of primitives plans in milliseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "verve/gl_asset_gen/geometry.h"
#include "verve/gl_asset_gen/geometry/variants.h"

namespace verve::gl_asset_gen {

// What decides whether a submesh may merge with another.
struct MergeKey {
    bool mergeable = false;  // false: morph targets, a blended material, an instanced node, --keep-submeshes
    std::uint32_t material = 0;
    Slots textures{};
    std::uint32_t streams = 0;  // bit a: stream a (vmesh::Attribute order) present
    bool operator==(const MergeKey&) const = default;
};

// What besides its geometry keeps a part from merging with any other.
struct MergeBlockers {
    bool blended = false;         // its material's alpha mode is BLEND
    bool instanced = false;       // its node is drawn instanced
    bool keep_submeshes = false;  // --keep-submeshes (Options::keep_submeshes): no part merges
};

// The key of geometry `g` drawn with `material` and `textures`: mergeable unless it has morph
// targets or one of `blockers` holds.
MergeKey merge_key(const Geometry& g, std::uint32_t material, const Slots& textures, const MergeBlockers& blockers);

// Groups parts (in order) into submeshes: each group lists part indices in increasing order, and
// groups are ordered by their first part. A part joins the first earlier group with an equal,
// mergeable key whose vertex total stays at most `max_vertices`; otherwise it starts a group.
std::vector<std::vector<std::size_t>> merge_groups(const std::vector<MergeKey>& keys,
                                                   const std::vector<std::uint32_t>& vertex_counts,
                                                   std::uint32_t max_vertices = 65535);

// Appends `part`'s vertices (every stream) and triangles (indices offset by into.vertex_count) to
// `into`. Contract: both have the same streams and no morph targets.
void append_geometry(Geometry& into, const Geometry& part);

// One output node: the input node it stands for (`source`; its name, instances and morph table),
// or kCombinedNode for the submeshes merged across nodes; `groups` its submeshes (part indices).
inline constexpr std::size_t kCombinedNode = SIZE_MAX;
// The most vertices of a part, and of a copy, that merges across nodes (above).
inline constexpr std::uint32_t kCrossNodeVertices = 1024;
inline constexpr std::uint32_t kSharedCopyVertices = 32;
struct NodeGroups {
    std::size_t source = kCombinedNode;
    std::vector<std::vector<std::size_t>> groups;
    bool operator==(const NodeGroups&) const = default;
};

// The output nodes of parts (in order) of input nodes: part i belongs to node `part_node[i]`
// (non-decreasing, below `node_count`). A part with `apart[i]` (of an instanced node, with
// --keep-nodes, or a copy kept for shared storage) groups only with its node's other apart parts;
// all other parts group together (merge_groups). A group within one node stays in that node; the
// groups that take parts of several nodes form the combined node, listed after the node of the
// first such group's first part. Nodes keep their order; a node without a group of its own is
// left out; each node's groups are in the order of their first part.
// (Not scene/instancing.h's plan_nodes, which decides the input nodes and their instances.)
std::vector<NodeGroups> plan_merged_nodes(const std::vector<MergeKey>& keys,
                                          const std::vector<std::uint32_t>& vertex_counts,
                                          const std::vector<std::size_t>& part_node, const std::vector<bool>& apart,
                                          std::size_t node_count, std::uint32_t max_vertices = 65535);

}  // namespace verve::gl_asset_gen
