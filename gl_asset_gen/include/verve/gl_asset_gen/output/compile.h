// gl_asset_gen: glTF 2.0 -> .vmesh. The library entry points that the thin main, the tests and
// the benchmarks all call (like gltfpack's gltfpack(input, output, report, settings)).
//
// Pipeline (compile.cpp), each step under its stage folder: load/ (validate/'s JSON passes before
// the parse, tinygltf, decompress) -> validate/ (structure; the data checks run beside what
// follows) -> textures/spec_gloss and scene/skin (converted copies, only when there is something to
// convert) -> scene/instancing (which placements stay instances) -> once per mesh primitive, in
// local space: geometry/primitives (read, strips and fans to lists, flat normals; scene/morph's
// targets with it), textures/materials (plan, UV transform baking), geometry/variants (the streams
// the variant needs), geometry/tangents (MikkTSpace, only where a normal map is bound and TANGENT
// is absent), geometry/optimize (weld, zero-area triangles, meshoptimizer order) -> once per node
// placing it: scene/bake_transforms (world space, winding, morph deltas) -> assemble, the morph
// atlas -> textures/ (decode, bake, encode) -> geometry/geometry_encode -> check, write atomically.
// The per-primitive and per-node work runs in parallel (in a task arena of Options::jobs threads);
// the output does not depend on it. Which folder may include which: gl_asset_gen/layers.txt.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "verve/diag/exit_code.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/geometry/geometry_encode.h"
#include "verve/gl_asset_gen/geometry/optimize.h"
#include "verve/gl_asset_gen/geometry/primitives.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/options.h"
#include "verve/gl_asset_gen/output/provenance.h"
#include "verve/gl_asset_gen/scene/instancing.h"
#include "verve/gl_asset_gen/scene/morph.h"
#include "verve/gl_asset_gen/textures/textures.h"

namespace verve::gl_asset_gen {

struct CompileStats {
    std::uint64_t source_bytes = 0;  // the .gltf/.glb plus external buffers and images
    std::uint64_t output_bytes = 0;  // the .vmesh written (0 before writing)
    std::uint32_t nodes = 0;         // vmesh nodes
    std::uint32_t submeshes = 0;
    std::uint32_t submeshes_merged = 0;  // primitives drawn as part of another's submesh (submesh_merge.h)
    std::uint32_t materials = 0;
    std::uint64_t triangles_in = 0;  // after strip/fan conversion, before dropping
    std::uint64_t triangles_out = 0;
    std::uint64_t vertices_out = 0;
    std::uint32_t tangents_generated = 0;   // submeshes whose tangents were generated (MikkTSpace)
    std::uint32_t tangents_kept = 0;        // submeshes whose glTF TANGENT was kept and baked
    std::uint32_t mirrored_nodes = 0;       // placements with a negative determinant
    std::uint32_t degenerate_nodes = 0;     // placements with a zero-scale transform
    std::uint32_t flattened_copies = 0;     // extra baked copies of meshes used by several nodes
    std::uint32_t uv_transforms_baked = 0;  // submeshes whose KHR_texture_transform went into the UVs
    PrimitiveStats primitives;
    OptimizeStats optimize;
    TextureStats textures;
    MorphStats morph;
    InstancingStats instancing;
    GeometryStats geometry;  // stream encodings and their largest errors (geometry_encode.h)
};

struct Compiled {
    vmesh::Mesh mesh;
    CompileStats stats;
};

// Compiles a loaded document (validate() is run first). nullopt when an error was reported.
std::optional<Compiled> compile(const Document& doc, const Options& options, diag::Reporter& reporter);

struct RunResult {
    diag::ExitCode exit = diag::ExitCode::Ok;
    CompileStats stats;
    std::vector<std::string> files_read;  // Document::files_read: what a depfile lists
};

// Loads `input`, compiles it and writes `output` atomically (a failure leaves no partial file and
// a previous output untouched). When `report` is set, writes the JSON report there whatever the
// outcome (docs/gl_asset_gen.md describes its keys). Exit codes: 0 ok, 1 invalid input, 3 I/O,
// 4 internal (the compiled model broke a vmesh invariant: a bug).
RunResult run(const std::filesystem::path& input, const std::filesystem::path& output, const Options& options,
              const std::optional<std::filesystem::path>& report, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
