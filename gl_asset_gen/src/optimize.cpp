// Stage 9, optimize (see optimize.h).
#include "verve/gl_asset_gen/optimize.h"

#include <meshoptimizer.h>

namespace verve::gl_asset_gen {
namespace {

void add_stream(std::vector<meshopt_Stream>& streams, const std::vector<float>& s, std::size_t n) {
    if (!s.empty()) streams.push_back({s.data(), n * sizeof(float), n * sizeof(float)});
}

}  // namespace

void weld_and_drop_degenerate(Geometry& g, OptimizeStats& stats) {
    if (g.vertex_count == 0) return;
    std::vector<meshopt_Stream> streams;
    add_stream(streams, g.position, 3);
    add_stream(streams, g.normal, 3);
    add_stream(streams, g.tangent, 4);
    add_stream(streams, g.uv0, 2);
    add_stream(streams, g.uv1, 2);
    add_stream(streams, g.color, 4);
    std::vector<unsigned int> remap(g.vertex_count);
    const std::size_t unique = meshopt_generateVertexRemapMulti(remap.data(), g.indices.data(), g.indices.size(),
                                                                g.vertex_count, streams.data(), streams.size());
    // remap[old] = new; gather_vertices wants new -> old.
    std::vector<std::uint32_t> inverse(unique, 0);
    for (std::size_t v = 0; v < g.vertex_count; ++v) {
        if (remap[v] != ~0u) inverse[remap[v]] = static_cast<std::uint32_t>(v);
    }
    stats.vertices_merged += g.vertex_count - unique;
    std::vector<std::uint32_t> kept;
    kept.reserve(g.indices.size());
    for (std::size_t t = 0; t + 2 < g.indices.size(); t += 3) {
        const std::uint32_t a = remap[g.indices[t]], b = remap[g.indices[t + 1]], c = remap[g.indices[t + 2]];
        if (a == b || b == c || a == c) {
            ++stats.degenerate_triangles_dropped;
            continue;
        }
        kept.insert(kept.end(), {a, b, c});
    }
    gather_vertices(g, inverse);
    g.indices = std::move(kept);
}

void optimize_order(Geometry& g) {
    if (g.indices.empty()) return;
    meshopt_optimizeVertexCache(g.indices.data(), g.indices.data(), g.indices.size(), g.vertex_count);
    meshopt_optimizeOverdraw(g.indices.data(), g.indices.data(), g.indices.size(), g.position.data(), g.vertex_count,
                             sizeof(float) * 3, 1.05f);
    std::vector<unsigned int> remap(g.vertex_count);
    const std::size_t used =
        meshopt_optimizeVertexFetchRemap(remap.data(), g.indices.data(), g.indices.size(), g.vertex_count);
    std::vector<std::uint32_t> inverse(used, 0);
    for (std::size_t v = 0; v < g.vertex_count; ++v) {
        if (remap[v] != ~0u) inverse[remap[v]] = static_cast<std::uint32_t>(v);
    }
    for (auto& i : g.indices) i = remap[i];
    gather_vertices(g, inverse);
}

}  // namespace verve::gl_asset_gen
