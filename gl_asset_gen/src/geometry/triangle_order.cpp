// Triangle order in independent chunks (see triangle_order.h).
#include "verve/gl_asset_gen/geometry/triangle_order.h"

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

// A chunk's vertices renumbered 0..n-1 in order of first use (its local ids are written over its
// part of the index buffer, so the chunks need no index copy: 24 MB less at the peak of a
// 2M-triangle mesh), and the positions of those when the overdraw pass reads them.
struct LocalChunk {
    std::vector<std::uint32_t> global;  // local id -> global vertex id
    std::vector<float> positions;       // 3 per local vertex (overdraw pass only)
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
            for (std::size_t i = begin; i < end; ++i) {
                const std::uint32_t v = indices[i];
                if (owner[v] != c) {
                    owner[v] = static_cast<std::uint32_t>(c);
                    local_id[v] = static_cast<std::uint32_t>(l.global.size());
                    l.global.push_back(v);
                }
                indices[i] = local_id[v];
            }
        }
    }
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
        LocalChunk& l = local[c];
        const std::size_t begin = c * chunk_indices;
        const std::size_t count = std::min(indices.size(), begin + chunk_indices) - begin;
        if (overdraw_threshold > 0) {
            l.positions.resize(l.global.size() * 3);
            for (std::size_t v = 0; v < l.global.size(); ++v) {
                for (std::size_t k = 0; k < 3; ++k)
                    l.positions[v * 3 + k] = positions[std::size_t{l.global[v]} * 3 + k];
            }
        }
        std::uint32_t* chunk = indices.data() + begin;
        order_one(chunk, count, l.global.size(), l.positions.data(), overdraw_threshold);
        for (std::size_t i = 0; i < count; ++i) chunk[i] = l.global[chunk[i]];
        l = LocalChunk{};
    });
}

}  // namespace verve::gl_asset_gen
