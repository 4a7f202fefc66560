// Instancing: which scene placements become GPU instances (the seed's instanced draw:
// one DRAW_PBR_INSTANCED per submesh over an 80-byte-stride instance buffer) and their matrices.
//
// Sources of instances:
//  - EXT_mesh_gpu_instancing on a node: instance i's world matrix is node_world * T_i * R_i * S_i
//    (TRANSLATION, ROTATION, SCALE accessors; float or, for ROTATION, normalized BYTE / SHORT as
//    the extension allows; an absent attribute is the identity), composed in double precision
//    and rounded to float32 once.
//  - A mesh placed by several plain nodes: the nodes that show the same mesh with the same
//    default morph weights and no skin share one instanced vmesh node once there are at least
//    kMinSharedUses of them (two: the second use already pays for an instanced draw, which costs
//    the same as a plain one, while a baked copy costs the mesh's whole vertex data again).
// Every use of one mesh with equal weights (plain or EXT) joins the same instanced node, in scene
// order, so a mesh is drawn with one instanced draw per submesh. Its vertices (and morph deltas)
// stay in the mesh's own space; the node's AABB is the union of the mesh's box under every
// instance matrix (its 8 corners transformed: conservative, one box for culling the whole draw).
// With `flatten` nothing is instanced: each use, and each EXT instance, is a baked copy.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/scene/bake_transforms.h"

namespace verve::gl_asset_gen {

inline constexpr std::size_t kMinSharedUses = 2;

// The EXT_mesh_gpu_instancing local matrices of `node` (T * R * S per instance), or nullopt when
// the node has no such extension. Codes: UNRESOLVED_REFERENCE and the other accessor codes,
// BadInstanceAttribute (a wrong accessor type, an unknown attribute, none at all),
// InstanceCountMismatch (attributes of different counts), NonFiniteTransform.
Expected<std::optional<std::vector<Mat4>>> read_gpu_instances(const Document& doc, int node);

// One vmesh node to build.
struct NodePlan {
    int node = 0;                            // the glTF node of the first use: mesh, skin, weights, name
    Mat4 world = kIdentity;                  // the baked placement when `instances` is empty
    std::vector<vmesh::Instance> instances;  // non-empty: drawn instanced, vertices in mesh space
    std::size_t source_nodes = 1;            // glTF nodes folded into this vmesh node
};

struct InstancingStats {
    std::uint32_t instanced_nodes = 0;       // vmesh nodes drawn instanced
    std::uint64_t instances = 0;             // instance records
    std::uint32_t mirrored_instances = 0;    // instance matrices with a negative determinant
    std::uint32_t gpu_instancing_nodes = 0;  // glTF nodes with EXT_mesh_gpu_instancing
};

// The vmesh nodes for the scene's placements (those with a mesh), in scene order of each
// node's first use.
Expected<std::vector<NodePlan>> plan_nodes(const Document& doc, const std::vector<Placement>& placements, bool flatten,
                                           InstancingStats& stats);

// The instance record of a world matrix (float32 columns, the mirrored flag from their determinant).
vmesh::Instance make_instance(const Mat4& world, int source_node);

}  // namespace verve::gl_asset_gen
