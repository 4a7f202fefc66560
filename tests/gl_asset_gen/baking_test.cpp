// Hierarchy baking checked against an independent recomputation (independent_gltf.h): world
// positions within 1e-5 of the scene's bounding-box diagonal, normals within 1e-4 rad, and every
// triangle of a mirrored node front-facing (its stored winding agrees with its baked normals).
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "corpus.h"
#include "independent_gltf.h"
#include "test_gltf.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;

namespace {

// Compiles through the library without reordering (--no-optimize), writes the .vmesh bytes and
// reads them back, so the comparison is against the file content.
vm::Mesh compile_file(const std::filesystem::path& path) {
    verve::diag::Reporter r;
    LoadFailure failure;
    auto doc = load(path, r, failure);
    REQUIRE(doc);
    // The corpus copy of Node_NegativeScale_* lacks Textures/MetallicRoughness_Nodes.png; this
    // test is about geometry, so a missing image is replaced by an embedded 1x1 PNG.
    const auto png = test::png_bytes();
    for (std::size_t i = 0; i < doc->image_bytes.size(); ++i) {
        if (doc->image_bytes[i].empty()) {
            doc->image_bytes[i] = png;
            doc->model.images[i].uri.clear();
        }
    }
    Options o;
    o.optimize = false;
    o.flatten_instances = true;
    o.keep_submeshes = true;  // one submesh per primitive, as the reference lists them (no merging)
    // Float32 streams: baking is checked at 1e-5 of the diagonal, corner by corner. Compact geometry
    // (1e-4 of the diagonal; meshopt's index codec rotates the corners of a triangle) is checked
    // in geometry_encode_test.cpp and tests/formats/vmesh_geometry_test.cpp.
    o.geometry.level = GeometryLevel::Raw;
    auto c = compile(*doc, o, r);
    if (!c) r.print(std::cerr);
    REQUIRE(c);
    auto bytes = vm::write(c->mesh);
    REQUIRE(bytes);
    auto back = vm::read(*bytes);
    REQUIRE(back);
    return std::move(*back);
}

double angle(const std::array<double, 3>& a, const float* b) {
    const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const double cr[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return std::atan2(std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), d);
}

void check_model(const std::filesystem::path& path) {
    INFO(path.string());
    const reference::Gltf gltf(path);
    const auto ref = independent::world_primitives(gltf);
    const vm::Mesh mesh = compile_file(path);
    REQUIRE(mesh.submeshes.size() == ref.size());

    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const auto& p : ref)
        for (const auto& c : p.corners)
            for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c.p[k]), hi[k] = std::max(hi[k], c.p[k]);
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const double pos_tol = 1e-5 * diag;

    double worst_pos = 0, worst_angle = 0;
    std::size_t corners = 0, mirrored_triangles = 0;
    for (std::size_t s = 0; s < ref.size(); ++s) {
        const auto& sm = mesh.submeshes[s];
        const auto& rp = ref[s];
        INFO("submesh " << s << " (node " << rp.node_name << ")");
        CHECK(mesh.nodes[sm.node].name == rp.node_name);
        const auto& P = sm.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
        const auto& N = sm.attributes[static_cast<std::size_t>(vm::Attribute::Normal)];
        REQUIRE(sm.indices.size() == rp.corners.size());
        const bool mirrored = rp.det < 0;
        for (std::size_t t = 0; t < sm.indices.size(); t += 3) {
            for (std::size_t k = 0; k < 3; ++k) {
                // A mirrored triangle is stored as (0, 2, 1).
                const std::size_t rk = mirrored ? (3 - k) % 3 : k;
                const auto& c = rp.corners[t + rk];
                const float* p = &P[sm.indices[t + k] * 3];
                const float* n = &N[sm.indices[t + k] * 3];
                for (int d = 0; d < 3; ++d) worst_pos = std::max(worst_pos, std::abs(p[d] - c.p[d]));
                worst_angle = std::max(worst_angle, angle(c.n, n));
                ++corners;
            }
            if (mirrored) {
                // Front-facing: the stored winding's geometric normal agrees with the baked normals.
                const float* a = &P[sm.indices[t] * 3];
                const float* b = &P[sm.indices[t + 1] * 3];
                const float* d = &P[sm.indices[t + 2] * 3];
                const double e1[3] = {double{b[0]} - a[0], double{b[1]} - a[1], double{b[2]} - a[2]};
                const double e2[3] = {double{d[0]} - a[0], double{d[1]} - a[1], double{d[2]} - a[2]};
                const double g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                     e1[0] * e2[1] - e1[1] * e2[0]};
                double navg[3] = {0, 0, 0};
                for (std::size_t k = 0; k < 3; ++k)
                    for (int q = 0; q < 3; ++q) navg[q] += rp.corners[t + k].n[q];
                const double area2 = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                if (area2 > 1e-12 * diag * diag) {
                    CHECK(g[0] * navg[0] + g[1] * navg[1] + g[2] * navg[2] > 0);
                    ++mirrored_triangles;
                }
            }
        }
    }
    CHECK(worst_pos <= pos_tol);
    CHECK(worst_angle <= 1e-4);
    WARN(path.filename().string() << ": " << corners << " corners, worst position error " << worst_pos << " (tolerance "
                                  << pos_tol << "), worst normal error " << worst_angle << " rad, "
                                  << mirrored_triangles << " mirrored triangles front-facing");
}

}  // namespace

TEST_CASE("baking: ReciprocatingSaw against an independent recomputation", "[baking][conformance]") {
    const std::filesystem::path sub = "models/khronos/ReciprocatingSaw/glTF/ReciprocatingSaw.gltf";
    VERVE_REQUIRE_CORPUS(sub);
    check_model(test::corpus() / sub);
}

TEST_CASE("baking: the negative-scale models against an independent recomputation", "[baking][conformance]") {
    for (const char* name :
         {"Node_NegativeScale_00.gltf", "Node_NegativeScale_01.gltf", "Node_NegativeScale_02.gltf"}) {
        const std::filesystem::path sub = std::filesystem::path("models/negative-scale") / name;
        VERVE_REQUIRE_CORPUS(sub);
        check_model(test::corpus() / sub);
    }
}
