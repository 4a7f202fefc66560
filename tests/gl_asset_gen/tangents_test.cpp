#include <catch2/catch.hpp>

#include <cmath>

#include "verve/gl_asset_gen/geometry/tangents.h"

using namespace verve::gl_asset_gen;

namespace {

// The quad of test_gltf.h: z = 0, normal +Z, u = x, v = 1 - y (glTF's v runs down the image).
Geometry quad(bool mirror_u = false) {
    Geometry g;
    g.vertex_count = 4;
    g.position = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    g.normal = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    g.uv0 = {0, 1, 1, 1, 1, 0, 0, 0};
    if (mirror_u) {
        for (std::size_t i = 0; i < 8; i += 2) g.uv0[i] = 1 - g.uv0[i];
    }
    g.indices = {0, 1, 2, 0, 2, 3};
    return g;
}

}  // namespace

TEST_CASE("tangents follow +u and the glTF handedness", "[tangents]") {
    Geometry g = quad();
    generate_tangents(g, g.uv0);
    REQUIRE(g.vertex_count == 4);  // nothing to split
    for (std::size_t v = 0; v < 4; ++v) {
        CHECK(g.tangent[v * 4 + 0] == Approx(1));
        CHECK(g.tangent[v * 4 + 1] == Approx(0).margin(1e-6));
        CHECK(g.tangent[v * 4 + 2] == Approx(0).margin(1e-6));
        // bitangent = cross(n, t) * w = +Y: up the image, where the normal map's green points.
        CHECK(g.tangent[v * 4 + 3] == 1.0f);
    }
}

TEST_CASE("mirrored UVs give the opposite handedness", "[tangents]") {
    Geometry g = quad(true);
    generate_tangents(g, g.uv0);
    for (std::size_t v = 0; v < 4; ++v) {
        CHECK(g.tangent[v * 4 + 0] == Approx(-1));
        CHECK(g.tangent[v * 4 + 3] == -1.0f);
    }
}

TEST_CASE("a vertex shared by mirrored halves is split", "[tangents]") {
    // Two quads side by side sharing the edge x = 1; the right one's u runs backwards.
    Geometry g;
    g.vertex_count = 6;
    g.position = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0};
    g.normal.assign(18, 0);
    for (std::size_t v = 0; v < 6; ++v) g.normal[v * 3 + 2] = 1;
    g.uv0 = {0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 0, 0};
    g.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    generate_tangents(g, g.uv0);
    CHECK(g.vertex_count == 8);  // vertices 1 and 2 get one copy per handedness
    for (std::size_t c = 0; c < g.indices.size(); ++c) {
        const float* t = &g.tangent[g.indices[c] * 4];
        const bool right = c >= 6;
        CHECK(t[3] == (right ? -1.0f : 1.0f));
    }
}

TEST_CASE("degenerate triangles, zero-area UVs and collapsed input stay finite", "[tangents]") {
    Geometry g;
    g.vertex_count = 5;
    g.position = {0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 0, 0, 0, 0};  // vertex 3 repeats 2, 4 repeats 0
    g.normal.assign(15, 0);
    for (std::size_t v = 0; v < 5; ++v) g.normal[v * 3 + 2] = 1;
    g.uv0.assign(10, 0.5f);  // every UV equal: zero UV area everywhere
    g.indices = {0, 1, 2, 2, 3, 4, 4, 0, 3};
    const auto t = mikktspace_corner_tangents(g.position, g.normal, g.uv0, g.indices);
    REQUIRE(t.size() == 36);
    for (std::size_t c = 0; c < 9; ++c) {
        const float* v = &t[c * 4];
        CHECK(std::isfinite(v[0] + v[1] + v[2] + v[3]));
        CHECK(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] == Approx(1));
        CHECK(std::abs(v[3]) == 1.0f);
    }
}
