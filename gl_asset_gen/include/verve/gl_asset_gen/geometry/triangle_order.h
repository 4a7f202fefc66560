// Triangle order for the GPU (part of optimize): meshoptimizer's vertex-cache order
// followed by its overdraw order, on independent chunks of a large index buffer, in parallel.
//
// Why chunks: meshopt_optimizeVertexCache is sequential and is most of a big mesh's compile time
// (63% of the instructions on a 2M-triangle grid), so one large primitive would keep one core
// busy and the others idle. Chunks of kTriangleOrderChunk consecutive triangles are ordered on
// their own (vertex ids compacted per chunk, so each pass works in a small, cache-resident
// table) and concatenated in their original order. The chunk size is a constant, never derived
// from the thread count, so the output is the same on any machine. What it costs is measured in
// docs/benchmarks.md: the vertex cache misses at the chunk seams (a few hundred triangles of
// 262,144) and the overdraw order, which now sorts clusters within a chunk instead of the whole
// mesh (source meshes are usually spatially coherent in their index order, so chunks are too).
// Index buffers of at most one chunk are ordered exactly as one meshoptimizer call would.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace verve::gl_asset_gen {

inline constexpr std::size_t kTriangleOrderChunk = std::size_t{1} << 18;  // triangles

// Reorders the triangles of `indices` (a triangle list over `vertex_count` vertices whose
// positions are `positions`, 3 floats each) in place: vertex-cache order, then overdraw order
// with meshoptimizer's threshold `overdraw_threshold` (1.05: at most 5% worse cache efficiency;
// 0: no overdraw pass, what gl_asset_gen runs, see optimize.h; `positions` is then not read and
// may be null).
void order_triangles(std::vector<std::uint32_t>& indices, std::size_t vertex_count, const float* positions,
                     float overdraw_threshold);

}  // namespace verve::gl_asset_gen
