// Submesh merging: the primitives of one node that would draw with the same state become one
// submesh (one SUBM + VENC record, one set of streams, one draw), as gltfpack merges them.
//
// Rules (docs/gl_asset_gen.md, "Submesh merging"): two submeshes of one node merge when
//   - they have the same vmesh material and the same texture per slot (so the same variant bits),
//   - the same streams (position, normal, tangent, uv0, uv1, color present or absent alike),
//   - neither has morph targets (each target's weights and atlas range are per primitive),
//   - the material is not alpha-blended (BLEND: the renderer orders blended draws per submesh),
//   - the node is not drawn instanced (its vertices stay in mesh space; kept apart as issue 14 asks),
//   - and the merged vertex count stays at most 65535 (u16 indices, as each part had).
// Nodes never merge with each other: each keeps its name and box for picking. Skinned meshes are
// baked in the rest pose before (skin.h) and merge like any other. Merged geometry is the parts'
// streams back to back, in submesh order, their indices offset by the vertices before them: the
// same world-space triangles, each with its own vertices. Quantisation (geometry_encode.h) then
// runs on the merged submesh as on any other, over its whole range. --keep-submeshes
// (Options::keep_submeshes) keeps every primitive its own submesh.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

// What decides whether a submesh may merge with another of its node.
struct MergeKey {
    bool mergeable = false;  // false: morph targets, a blended material or an instanced node
    std::uint32_t material = 0;
    std::array<std::int32_t, 5> textures{};
    std::uint32_t streams = 0;  // bit a: stream a (vmesh::Attribute order) present
    bool operator==(const MergeKey&) const = default;
};

// The key of geometry `g` drawn with `material` (`blended`: its alpha mode is BLEND) and
// `textures`, in a node that is `instanced` or not.
MergeKey merge_key(const Geometry& g, std::uint32_t material, bool blended, const std::array<std::int32_t, 5>& textures,
                   bool instanced);

// Groups parts (in order) into submeshes: each group lists part indices in increasing order, and
// groups are ordered by their first part. A part joins the first earlier group with an equal,
// mergeable key whose vertex total stays at most `max_vertices`; otherwise it starts a group.
std::vector<std::vector<std::size_t>> merge_groups(const std::vector<MergeKey>& keys,
                                                   const std::vector<std::uint32_t>& vertex_counts,
                                                   std::uint32_t max_vertices = 65535);

// Appends `part`'s vertices (every stream) and triangles (indices offset by into.vertex_count) to
// `into`. Contract: both have the same streams and no morph targets.
void append_geometry(Geometry& into, const Geometry& part);

}  // namespace verve::gl_asset_gen
