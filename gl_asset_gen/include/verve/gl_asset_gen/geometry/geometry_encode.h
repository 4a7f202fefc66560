// The compact geometry stage (--geometry raw|quantized|compressed): each submesh's float streams
// quantized into vmesh 1.1's normalized integer attributes (vmesh_geometry.h) and, at the
// compressed level, coded with meshoptimizer's codecs when the file is written; with the largest
// error of every stream against its float source, for --report.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "verve/formats/vmesh.h"
#include "verve/formats/vmesh_geometry.h"
#include "verve/gl_asset_gen/geometry_options.h"

namespace verve::gl_asset_gen {

// One attribute over every submesh: the formats and bit range used and the largest error.
struct StreamSummary {
    std::uint32_t streams = 0;                 // submeshes storing the attribute
    std::uint32_t float_streams = 0;           // of which kept float32 (raw level, or a range the bits cannot hold)
    std::uint32_t min_bits = 0, max_bits = 0;  // over quantized streams
    double max_error = 0;                      // units of vmesh::StreamError
    double max_error_relative = 0;             // positions: / scene diagonal; uvs: in texels (0 where no texture)
};

struct GeometryStats {
    std::string level = "raw";
    double scene_diagonal = 0;
    std::array<StreamSummary, vmesh::kAttributeCount> attributes{};
    std::uint64_t float_vertex_bytes = 0;  // the vertex streams as float32 (GPU bytes at the raw level)
    std::uint64_t gpu_vertex_bytes = 0;    // as uploaded
};

// The world-space diagonal of every node box of `mesh` (instances and morph extremes included):
// the scale of the position budgets. 0 without nodes.
double scene_diagonal(const vmesh::Mesh& mesh);

// Quantizes every submesh of `mesh` (textures must be final: uv budgets use their sizes) and
// sets the meshopt flag at the compressed level. Deterministic whatever the thread count.
GeometryStats encode_geometry(vmesh::Mesh& mesh, const GeometryOptions& options);

// The report's "geometry" object (docs/gl_asset_gen.md, "Report").
nlohmann::ordered_json geometry_report_json(const GeometryStats& stats);

// "raw", "quantized", "compressed".
const char* geometry_level_name(GeometryLevel level);

}  // namespace verve::gl_asset_gen
