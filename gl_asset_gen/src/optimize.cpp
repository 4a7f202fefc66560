// Stage 9, optimize (see optimize.h).
#include "verve/gl_asset_gen/optimize.h"

#include <meshoptimizer.h>

#include "verve/gl_asset_gen/triangle_order.h"

namespace verve::gl_asset_gen {
namespace {

void add_stream(std::vector<meshopt_Stream>& streams, const std::vector<float>& s, std::size_t n) {
    if (!s.empty()) streams.push_back({s.data(), n * sizeof(float), n * sizeof(float)});
}

}  // namespace

void optimize(Geometry& g, bool reorder, OptimizeStats& stats) {
    if (g.vertex_count == 0) return;
    std::vector<meshopt_Stream> streams;
    add_stream(streams, g.position, 3);
    add_stream(streams, g.normal, 3);
    add_stream(streams, g.tangent, 4);
    add_stream(streams, g.uv0, 2);
    add_stream(streams, g.uv1, 2);
    add_stream(streams, g.color, 4);
    // 1. Weld: remap[old] = new, in order of first use by the index buffer.
    std::vector<unsigned int> remap(g.vertex_count);
    const std::size_t unique = meshopt_generateVertexRemapMulti(
        remap.data(), g.indices.data(), g.indices.size(), g.vertex_count, streams.data(), streams.size());
    std::vector<std::uint32_t> source(unique, 0);  // welded vertex -> original vertex
    for (std::size_t v = 0; v < g.vertex_count; ++v) {
        if (remap[v] != ~0u) source[remap[v]] = static_cast<std::uint32_t>(v);
    }
    stats.vertices_merged += g.vertex_count - unique;
    // 2. Drop triangles with a repeated (welded) index, compacting in place.
    std::size_t kept = 0;
    for (std::size_t t = 0; t + 2 < g.indices.size(); t += 3) {
        const std::uint32_t a = remap[g.indices[t]], b = remap[g.indices[t + 1]], c = remap[g.indices[t + 2]];
        if (a == b || b == c || a == c) {
            ++stats.degenerate_triangles_dropped;
            continue;
        }
        g.indices[kept++] = a;
        g.indices[kept++] = b;
        g.indices[kept++] = c;
    }
    g.indices.resize(kept);
    std::vector<unsigned int>().swap(remap);
    if (reorder && !g.indices.empty()) {
        // 3. Orders on the welded vertices; only the positions are needed, read through `source`.
        std::vector<float> welded_pos(unique * 3);
        for (std::size_t v = 0; v < unique; ++v) {
            for (std::size_t c = 0; c < 3; ++c)
                welded_pos[v * 3 + c] = g.position[std::size_t{source[v]} * 3 + c];
        }
        order_triangles(g.indices, unique, welded_pos.data(), 1.05f);
        std::vector<float>().swap(welded_pos);
        std::vector<unsigned int> fetch(unique);
        const std::size_t used =
            meshopt_optimizeVertexFetchRemap(fetch.data(), g.indices.data(), g.indices.size(), unique);
        std::vector<std::uint32_t> final_source(used, 0);
        for (std::size_t v = 0; v < unique; ++v) {
            if (fetch[v] != ~0u) final_source[fetch[v]] = source[v];
        }
        for (auto& i : g.indices) i = fetch[i];
        source = std::move(final_source);
    }
    gather_vertices(g, source);
}

}  // namespace verve::gl_asset_gen
