// order_triangles: a permutation of the triangles (winding kept), exactly meshoptimizer's order
// below one chunk, and a vertex-cache efficiency close to the unchunked order above it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <meshoptimizer.h>

#include "verve/gl_asset_gen/geometry/triangle_order.h"

namespace gag = verve::gl_asset_gen;

namespace {

struct Grid {
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;
    std::size_t vertices = 0;
};

// An n x n quad grid in row order (the coherent order real meshes mostly have).
Grid make_grid(std::uint32_t n) {
    Grid g;
    g.vertices = std::size_t{n + 1} * (n + 1);
    for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i <= n; ++i) g.positions.insert(g.positions.end(), {float(i), 0.f, float(j)});
    for (std::uint32_t j = 0; j < n; ++j) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, c = a + n + 1;
            g.indices.insert(g.indices.end(), {a, c, a + 1, a + 1, c, c + 1});
        }
    }
    return g;
}

// Each triangle rotated so its smallest index comes first (winding kept), then sorted.
std::vector<std::array<std::uint32_t, 3>> canonical(const std::vector<std::uint32_t>& idx) {
    std::vector<std::array<std::uint32_t, 3>> t;
    for (std::size_t i = 0; i < idx.size(); i += 3) {
        std::array<std::uint32_t, 3> a{idx[i], idx[i + 1], idx[i + 2]};
        std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
        t.push_back(a);
    }
    std::sort(t.begin(), t.end());
    return t;
}

float acmr(const std::vector<std::uint32_t>& idx, std::size_t vertices) {
    return meshopt_analyzeVertexCache(idx.data(), idx.size(), vertices, 16, 0, 0).acmr;
}

}  // namespace

TEST_CASE("order_triangles below one chunk is exactly meshoptimizer's order", "[optimize]") {
    Grid g = make_grid(64);
    std::vector<std::uint32_t> expected = g.indices;
    meshopt_optimizeVertexCache(expected.data(), expected.data(), expected.size(), g.vertices);
    meshopt_optimizeOverdraw(expected.data(), expected.data(), expected.size(), g.positions.data(), g.vertices,
                             sizeof(float) * 3, 1.05f);
    gag::order_triangles(g.indices, g.vertices, g.positions.data(), 1.05f);
    CHECK(g.indices == expected);
}

TEST_CASE("order_triangles over several chunks keeps every triangle and the cache efficiency", "[optimize]") {
    // 2 * 400^2 = 320,000 triangles: two chunks.
    const Grid g = make_grid(400);
    REQUIRE(g.indices.size() / 3 > gag::kTriangleOrderChunk);
    std::vector<std::uint32_t> whole = g.indices;
    meshopt_optimizeVertexCache(whole.data(), whole.data(), whole.size(), g.vertices);
    meshopt_optimizeOverdraw(whole.data(), whole.data(), whole.size(), g.positions.data(), g.vertices,
                             sizeof(float) * 3, 1.05f);
    std::vector<std::uint32_t> chunked = g.indices;
    gag::order_triangles(chunked, g.vertices, g.positions.data(), 1.05f);

    CHECK(canonical(chunked) == canonical(g.indices));
    const float a_whole = acmr(whole, g.vertices), a_chunked = acmr(chunked, g.vertices);
    INFO("ACMR whole " << a_whole << ", chunked " << a_chunked << ", source order " << acmr(g.indices, g.vertices));
    CHECK(a_chunked <= a_whole * 1.01f);

    // Deterministic: a second run gives the same order.
    std::vector<std::uint32_t> again = g.indices;
    gag::order_triangles(again, g.vertices, g.positions.data(), 1.05f);
    CHECK(again == chunked);
}
