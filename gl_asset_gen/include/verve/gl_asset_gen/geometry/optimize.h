// Optimize: meshoptimizer passes on one submesh (zeux/meshoptimizer, 0.18).
//
// 1. Vertices identical in every stream are merged (meshopt_generateVertexRemapMulti); with morph
//    targets, only vertices whose deltas are identical too (the same rule, our own hash weld).
//    Deltas follow their vertices through every reorder (gather_vertices).
// 2. Triangles with a repeated index (zero area by construction) are dropped and counted; every
//    other triangle is kept, including positionally degenerate ones.
// 3. Vertex-cache order (meshopt_optimizeVertexCache, Forsyth-style with a 16-entry FIFO model)
//    and vertex-fetch order (meshopt_optimizeVertexFetchRemap), which also drops unreferenced
//    vertices. No overdraw pass: its cluster order costs more coded bytes than it is worth to a
//    page that downloads them (optimize.cpp has the measurement).
#pragma once

#include <cstdint>

#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

struct OptimizeStats {
    std::uint64_t vertices_merged = 0;
    std::uint64_t degenerate_triangles_dropped = 0;
};

// Steps 1 to 3 (3 only when `reorder`; 1 and 2 always: merging changes nothing a renderer can
// see). The vertex streams are gathered once, after the last pass has decided their order.
void optimize(Geometry& g, bool reorder, OptimizeStats& stats);

}  // namespace verve::gl_asset_gen
