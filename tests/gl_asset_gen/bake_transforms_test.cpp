#include <catch2/catch.hpp>

#include <cmath>

#include "verve/gl_asset_gen/scene/bake_transforms.h"

using namespace verve::gl_asset_gen;

namespace {

Geometry triangle() {
    Geometry g;
    g.vertex_count = 3;
    g.position = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    g.normal = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    g.tangent = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
    g.indices = {0, 1, 2};
    return g;
}

Mat4 scale(double x, double y, double z) {
    return {x, 0, 0, 0, 0, y, 0, 0, 0, 0, z, 0, 0, 0, 0, 1};
}

}  // namespace

TEST_CASE("TRS composes as T * R * S, in double", "[bake]") {
    tinygltf::Node n;
    n.translation = {1, 2, 3};
    n.rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};  // 90 degrees about +Z
    n.scale = {2, 2, 2};
    const Mat4 m = local_matrix(n);
    // (1, 0, 0) -> scaled (2, 0, 0) -> rotated (0, 2, 0) -> translated (1, 4, 3).
    CHECK(m[0] * 1 + m[12] == Approx(1).margin(1e-12));
    CHECK(m[1] * 1 + m[13] == Approx(4));
    CHECK(m[14] == Approx(3));
    tinygltf::Node mat;
    mat.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
    CHECK(local_matrix(mat)[12] == 5);
}

TEST_CASE("normals use the inverse-transpose under non-uniform scale", "[bake]") {
    Geometry g;
    g.vertex_count = 1;
    g.position = {0, 0, 0};
    const double s = std::sqrt(0.5);
    g.normal = {static_cast<float>(s), static_cast<float>(s), 0};
    g.indices = {};
    bake(g, make_bake_transform(scale(2, 1, 1)));
    // M^-T n = (0.5 s, s, 0), normalised: (1, 2, 0) / sqrt(5).
    CHECK(g.normal[0] == Approx(1 / std::sqrt(5.0)));
    CHECK(g.normal[1] == Approx(2 / std::sqrt(5.0)));
}

TEST_CASE("a mirroring transform flips the winding and the tangent handedness", "[bake]") {
    Geometry g = triangle();
    const auto t = make_bake_transform(scale(-1, 1, 1));
    CHECK(t.mirrored);
    CHECK_FALSE(t.degenerate);
    bake(g, t);
    CHECK(g.indices == std::vector<std::uint32_t>{0, 2, 1});
    CHECK(g.tangent[3] == -1.0f);
    CHECK(g.tangent[0] == -1.0f);
    // The normal stays +Z (the mirror is in x), and the flipped triangle faces it.
    CHECK(g.normal[2] == 1.0f);
    const float* p0 = &g.position[0];
    const float* p1 = &g.position[3 * g.indices[1]];
    const float* p2 = &g.position[3 * g.indices[2]];
    const double cz = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    CHECK(cz > 0);
}

TEST_CASE("a zero-scale transform is flagged and gives finite results", "[bake]") {
    for (const Mat4& m : {scale(0, 1, 1), scale(0, 0, 1), scale(0, 0, 0)}) {
        Geometry g = triangle();
        const auto t = make_bake_transform(m);
        CHECK(t.degenerate);
        bake(g, t);
        for (float v : g.position) CHECK(std::isfinite(v));
        for (std::size_t i = 0; i < 3; ++i) {
            const float* n = &g.normal[i * 3];
            CHECK(std::isfinite(n[0] + n[1] + n[2]));
            CHECK(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] == Approx(1));
            const float* tg = &g.tangent[i * 4];
            CHECK(tg[0] * tg[0] + tg[1] * tg[1] + tg[2] * tg[2] == Approx(1));
        }
    }
}

TEST_CASE("the hierarchy is walked depth first with composed matrices", "[bake]") {
    tinygltf::Model m;
    m.nodes.resize(3);
    m.nodes[0].translation = {1, 0, 0};
    m.nodes[0].children = {1};
    m.nodes[1].translation = {0, 1, 0};
    m.nodes[2].translation = {0, 0, 1};
    m.scenes.resize(1);
    m.scenes[0].nodes = {0, 2};
    m.defaultScene = 0;
    const auto p = scene_placements(m);
    REQUIRE(p.size() == 3);
    CHECK(p[0].node == 0);
    CHECK(p[1].node == 1);
    CHECK(p[1].world[12] == 1);
    CHECK(p[1].world[13] == 1);
    CHECK(p[2].node == 2);
    CHECK(p[2].world[14] == 1);
}
