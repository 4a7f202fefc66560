// Morph targets: glTF morph targets read, kept attached to their vertices, baked and
// packed into the vmesh morph atlas (docs/formats/vmesh.md, "Morph atlas"; the seed's morph
// targets sampled in the vertex shader).
//
// Reading. POSITION, NORMAL and TANGENT deltas of every target (any accessor layout read_accessor
// takes: normalized integers, sparse, no buffer view = zeros); an absent attribute is a zero
// delta; other target attributes (TEXCOORD_n, COLOR_n) are ignored with MorphAttributeIgnored.
// Non-finite values become 0 with ACCESSOR_INVALID_FLOAT, as for base attributes.
//
// Derived streams stay consistent with their deltas:
//  - flat normals (the primitive has no NORMAL): the normal delta of a corner is the flat normal
//    of its triangle in the target's shape minus the base one (exact at weight 1);
//  - generated tangents (MikkTSpace on the base shape): the tangent delta re-orthogonalises the
//    base tangent against the morphed normal at weight 1 (Gram-Schmidt), t1 - t.
//
// Baking (the linear part only, never the translation; M the 3x3 part of the world matrix,
// N = sign(det M) cof(M) the normal matrix of bake_transforms.h):
//   dp' = M dp
//   dn' = N dn / |N n|       (not renormalised: scaled like its base normal n, so that
//                             normalize(n' + w dn') = normalize(N (n + w dn)) exactly)
//   dt' = M dt / |M t|       (likewise for tangents)
// A zero |N n| or |M t| (degenerate transform) gives a zero delta.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/geometry.h"
#include "verve/gl_asset_gen/scene/bake_transforms.h"

namespace verve::gl_asset_gen {

// Reads the targets of `prim` (at JSON pointer `prim_ptr`) into g.targets, one per glTF target,
// for g's vertices as read (before any remap). Codes: accessor errors (accessors.h),
// MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT, MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT.
std::optional<diag::Diagnostic> read_morph_targets(const Document& doc, const tinygltf::Primitive& prim,
                                                   const std::string& prim_ptr, Geometry& g, diag::Reporter& reporter);

// Normal deltas of generated flat normals. Contract: g unwelded by generate_flat_normals (vertex
// i is corner i of the triangle list).
void flat_normal_deltas(Geometry& g);

// Tangent deltas of generated tangents (see the file comment). Contract: g.tangent and g.normal present.
void generated_tangent_deltas(Geometry& g);

// Drops the tangent deltas of a geometry that keeps no tangent stream.
void prune_morph_streams(Geometry& g);

// Bakes the deltas of g by `t` (the formulas above). Call it before bake(g, t), which changes the
// base normals and tangents the delta scaling reads.
void bake_morph_targets(Geometry& g, const BakeTransform& t);

// Grows [lo, hi] by every position g can take for weights in [0, 1] per target (per vertex and
// axis: p + the sum of the negative deltas .. p + the sum of the positive ones), the deltas
// rounded as `encoding` stores them; without targets, by the base positions.
void morphed_bounds(const Geometry& g, vmesh::MorphEncoding encoding, std::array<float, 3>& lo,
                    std::array<float, 3>& hi);

// The target table of a mesh placed by `node`: names from mesh.extras.targetNames (a
// MorphNamesIgnored warning when it is not an array of one string per target), default weights
// node.weights, else mesh.weights, else 0. Empty when the mesh has no targets.
// Codes: MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT, MESH_INVALID_WEIGHTS_COUNT, NODE_WEIGHTS_INVALID.
Expected<std::vector<vmesh::MorphTarget>> morph_target_table(const Document& doc, int node, diag::Reporter& reporter);

// How a compilation stores its atlas.
struct MorphAtlasOptions {
    vmesh::MorphEncoding encoding = vmesh::MorphEncoding::Rgba16f;  // the float atlas (Rgba16f or Rgba32f)
    std::uint32_t max_width = 2048;  // texels per row (2048: the WebGL2 minimum MAX_TEXTURE_SIZE)
    // Code the atlas as int16-meshopt (vmesh_morph.h): position deltas within `position_budget` of
    // the scene diagonal, normals within 1 degree, tangents within 2 (at weight 1, against the float
    // delta); an atlas the codes cannot hold within them stays RGBA32F (MorphAtlasFloat warning).
    bool coded = false;
    double position_budget = 1e-4;
};

struct MorphStats {
    std::string encoding;     // "rgba16f", "rgba32f" or "int16-meshopt"; empty without morph targets
    std::uint32_t width = 0;  // atlas texels
    std::uint32_t height = 0;
    std::vector<vmesh::MorphTarget> table;  // the target records (names, weights, max_error)
    std::uint32_t morphed_submeshes = 0;
    double max_position_error = 0;            // largest quantisation error of any position delta (model units)
    double max_normal_error = 0;              // the same for normal deltas (unitless)
    std::vector<double> target_normal_error;  // per target record
    // int16-meshopt: per target record, the tangent error (degrees) and the code bits of its
    // position, normal, tangent deltas; the scene diagonal the position budget is a fraction of.
    std::vector<double> target_tangent_error;
    std::vector<std::array<std::uint32_t, 3>> target_bits;
    double scene_diagonal = 0;
    double max_normal_error_degrees = 0;
    double max_tangent_error = 0;  // degrees
};

// Collects the deltas of each morphed submesh in file order and packs the atlas: submeshes back
// to back from texel 0, each `texels_per_vertex` (2, or 3 with a tangent stream) texels per vertex
// and target; rows of `max_width` texels (fewer when everything fits in one row).
class MorphAtlasBuilder {
  public:
    explicit MorphAtlasBuilder(MorphAtlasOptions options) : options_(options) {}
    // The encoding whose rounding bounds must allow for (a coded atlas is quantized from exact floats).
    vmesh::MorphEncoding encoding() const { return options_.coded ? vmesh::MorphEncoding::Rgba32f : options_.encoding; }

    // Appends a target table (a vmesh node's); returns the index of its first record.
    std::uint32_t add_targets(std::vector<vmesh::MorphTarget> table);

    // Records the deltas of `s` (already in the mesh's submesh list at `submesh_index`), whose
    // targets are records [first_target, first_target + targets.size()); sets its morph fields
    // except morph_base_texel, which finish() sets.
    void add_submesh(vmesh::Submesh& s, std::size_t submesh_index, std::uint32_t first_target,
                     std::vector<Geometry::MorphTarget> targets);

    // Encodes the atlas into `mesh` (sets morph_base_texel of every recorded submesh);
    // `scene_diagonal` (of the final node boxes) scales the coded form's position budget. Errors:
    // MorphDeltaOutOfRange (a delta beyond float16's range with RGBA16F), MorphAtlasTooLarge
    // (more rows than vmesh allows); warning MorphAtlasBeyondWebGL2 (more than 2048 rows).
    std::optional<diag::Diagnostic> finish(vmesh::Mesh& mesh, const std::string& file, diag::Reporter& reporter,
                                           MorphStats& stats, double scene_diagonal);

  private:
    // Quantizes the finished RGBA32F atlas into int16-meshopt, or warns and keeps it.
    void code_atlas(vmesh::Mesh& mesh, const std::string& file, diag::Reporter& reporter, MorphStats& stats,
                    std::vector<double>& position_error, std::vector<double>& normal_error);
    struct Pending {
        std::size_t submesh = 0;
        std::vector<Geometry::MorphTarget> targets;
    };
    MorphAtlasOptions options_;
    std::vector<vmesh::MorphTarget> table_;
    std::vector<Pending> pending_;
};

}  // namespace verve::gl_asset_gen
