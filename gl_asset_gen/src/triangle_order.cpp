// Triangle order in independent chunks (see triangle_order.h).
#include "verve/gl_asset_gen/triangle_order.h"

#include <algorithm>
#include <vector>

#include <meshoptimizer.h>
#include <tbb/parallel_for.h>

namespace verve::gl_asset_gen {
namespace {

// One meshoptimizer pass pair over `indices` (any vertex ids below vertex_count); threshold 0: the
// vertex-cache pass alone.
void order_one(std::uint32_t* indices, std::size_t count, std::size_t vertex_count, const float* positions,
               float threshold) {
    meshopt_optimizeVertexCache(indices, indices, count, vertex_count);
    if (threshold > 0)
        meshopt_optimizeOverdraw(indices, indices, count, positions, vertex_count, sizeof(float) * 3, threshold);
}

// A chunk with its vertices renumbered 0..n-1 in order of first use, and the positions of those.
struct LocalChunk {
    std::vector<std::uint32_t> indices;  // local ids
    std::vector<std::uint32_t> global;   // local id -> global vertex id
    std::vector<float> positions;        // 3 per local vertex
};

}  // namespace

void order_triangles(std::vector<std::uint32_t>& indices, std::size_t vertex_count, const float* positions,
                     float overdraw_threshold) {
    const std::size_t chunk_indices = kTriangleOrderChunk * 3;
    if (indices.size() <= chunk_indices) {
        order_one(indices.data(), indices.size(), vertex_count, positions, overdraw_threshold);
        return;
    }
    const std::size_t chunks = (indices.size() + chunk_indices - 1) / chunk_indices;
    // Renumbering, sequentially: one pass over the indices with a table over the whole mesh
    // (sorting each chunk's ids in parallel instead costs more than the ordering it frees up).
    std::vector<LocalChunk> local(chunks);
    {
        std::vector<std::uint32_t> local_id(vertex_count), owner(vertex_count, ~0u);
        for (std::size_t c = 0; c < chunks; ++c) {
            const std::size_t begin = c * chunk_indices;
            const std::size_t end = std::min(indices.size(), begin + chunk_indices);
            LocalChunk& l = local[c];
            l.indices.resize(end - begin);
            for (std::size_t i = begin; i < end; ++i) {
                const std::uint32_t v = indices[i];
                if (owner[v] != c) {
                    owner[v] = static_cast<std::uint32_t>(c);
                    local_id[v] = static_cast<std::uint32_t>(l.global.size());
                    l.global.push_back(v);
                }
                l.indices[i - begin] = local_id[v];
            }
        }
    }
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        LocalChunk& l = local[c];
        l.positions.resize(l.global.size() * 3);
        for (std::size_t v = 0; v < l.global.size(); ++v) {
            for (std::size_t k = 0; k < 3; ++k) l.positions[v * 3 + k] = positions[std::size_t{l.global[v]} * 3 + k];
        }
        order_one(l.indices.data(), l.indices.size(), l.global.size(), l.positions.data(), overdraw_threshold);
        const std::size_t begin = c * chunk_indices;
        for (std::size_t i = 0; i < l.indices.size(); ++i) indices[begin + i] = l.global[l.indices[i]];
        l = LocalChunk{};
    });
}

}  // namespace verve::gl_asset_gen
