// Optimize (see optimize.h).
#include "verve/gl_asset_gen/geometry/optimize.h"

#include <cstring>
#include <unordered_map>

#include <meshoptimizer.h>

#include "verve/gl_asset_gen/geometry/triangle_order.h"

namespace verve::gl_asset_gen {
namespace {

void add_stream(std::vector<meshopt_Stream>& streams, const std::vector<float>& s, std::size_t n) {
    if (!s.empty()) streams.push_back({s.data(), n * sizeof(float), n * sizeof(float)});
}

// The weld of a morphed geometry: meshopt_generateVertexRemapMulti's result (remap[old] = new in
// order of first use by the index buffer, ~0u for unused vertices, vertices equal bit for bit in
// every stream merged), with the morph deltas compared too. meshoptimizer takes at most 16
// streams of 256 bytes, fewer than 8 targets with tangents need, hence this version.
std::size_t weld_morphed(std::vector<unsigned int>& remap, const Geometry& g) {
    struct Stream {
        const float* data;
        std::size_t n;
    };
    std::vector<Stream> streams;
    auto add = [&streams](const std::vector<float>& s, std::size_t n) {
        if (!s.empty()) streams.push_back({s.data(), n});
    };
    add(g.position, 3);
    add(g.normal, 3);
    add(g.tangent, 4);
    add(g.uv0, 2);
    add(g.uv1, 2);
    add(g.color, 4);
    for (const auto& t : g.targets) {
        add(t.position, 3);
        add(t.normal, 3);
        add(t.tangent, 3);
    }
    auto hash = [&streams](std::uint32_t v) {
        std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the vertex's bytes
        for (const Stream& s : streams) {
            const auto* b = reinterpret_cast<const unsigned char*>(s.data + std::size_t{v} * s.n);
            for (std::size_t i = 0; i < s.n * sizeof(float); ++i) h = (h ^ b[i]) * 1099511628211ull;
        }
        return h;
    };
    auto equal = [&streams](std::uint32_t a, std::uint32_t b) {
        for (const Stream& s : streams)
            if (std::memcmp(s.data + std::size_t{a} * s.n, s.data + std::size_t{b} * s.n, s.n * sizeof(float)) != 0)
                return false;
        return true;
    };
    std::unordered_multimap<std::uint64_t, std::uint32_t> seen;  // hash -> first vertex with it
    std::size_t next = 0;
    for (const std::uint32_t v : g.indices) {
        if (remap[v] != ~0u) continue;
        const std::uint64_t h = hash(v);
        const auto [lo, hi] = seen.equal_range(h);
        for (auto it = lo; it != hi && remap[v] == ~0u; ++it)
            if (equal(v, it->second)) remap[v] = remap[it->second];
        if (remap[v] != ~0u) continue;
        remap[v] = static_cast<unsigned int>(next++);
        seen.emplace(h, v);
    }
    return next;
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
    std::vector<unsigned int> remap(g.vertex_count, ~0u);
    const std::size_t unique = g.targets.empty()
                                   ? meshopt_generateVertexRemapMulti(remap.data(), g.indices.data(), g.indices.size(),
                                                                      g.vertex_count, streams.data(), streams.size())
                                   : weld_morphed(remap, g);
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
        // 3. Orders on the welded vertices: the vertex-cache pass only, no overdraw pass, so no
        // positions are needed. Measured 2026-12-23 on ReciprocatingSaw, compact defaults: an
        // overdraw threshold of 1.05 cuts meshoptimizer's overdraw estimate from 1.128 to 1.060 and
        // costs 13.0 kB (2.1%; its reordered clusters code worse in both meshopt codecs), 1.0
        // reaches 1.075 for 1.7 kB; with either the file stays above gltfpack -cc's (issue 14's
        // bound), without it below.
        order_triangles(g.indices, unique, nullptr, 0.0f);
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
