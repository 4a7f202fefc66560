#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/geometry/primitives.h"

using namespace verve::gl_asset_gen;
using verve::gl_asset_gen::test::Bin;

namespace {

// Five vertices along a zig-zag, drawn with `mode`, optionally without normals.
Document strip_document(int mode, bool normals) {
    Bin bin;
    const auto op = bin.append(std::vector<float>{0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0});
    const auto on = bin.append(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", 60}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", 60}}};
    j["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 5}, {"type", "VEC3"}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", 5}, {"type", "VEC3"}}};
    nlohmann::json attrs = {{"POSITION", 0}};
    if (normals) attrs["NORMAL"] = 1;
    j["meshes"] = {{{"primitives", {{{"attributes", attrs}, {"mode", mode}}}}}};
    verve::diag::Reporter r;
    auto d = test::load_json(j, r);
    REQUIRE(d);
    return std::move(*d);
}

}  // namespace

TEST_CASE("triangle strips become lists with the spec's alternating order", "[primitives]") {
    const auto doc = strip_document(5, true);
    verve::diag::Reporter r;
    PrimitiveStats stats;
    auto g = read_primitive(doc, 0, 0, r, stats);
    REQUIRE(g);
    REQUIRE(g->has_value());
    CHECK((*g)->indices == std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4});
    CHECK(stats.strips_and_fans == 1);
}

TEST_CASE("triangle fans become lists", "[primitives]") {
    const auto doc = strip_document(6, true);
    verve::diag::Reporter r;
    PrimitiveStats stats;
    auto g = read_primitive(doc, 0, 0, r, stats);
    REQUIRE(g);
    CHECK((*g)->indices == std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0});
}

TEST_CASE("points and lines are skipped with a warning", "[primitives]") {
    for (int mode : {0, 1, 2, 3}) {
        const auto doc = strip_document(mode, true);
        verve::diag::Reporter r;
        PrimitiveStats stats;
        auto g = read_primitive(doc, 0, 0, r, stats);
        REQUIRE(g);
        CHECK_FALSE(g->has_value());
        REQUIRE(r.diagnostics().size() == 1);
        CHECK(r.diagnostics()[0].code == "PrimitiveSkipped");
        CHECK(r.diagnostics()[0].pointer == "/meshes/0/primitives/0/mode");
    }
}

TEST_CASE("missing normals are generated flat on unwelded triangles", "[primitives]") {
    const auto doc = strip_document(4, false);  // one triangle from the first three vertices
    verve::diag::Reporter r;
    PrimitiveStats stats;
    auto g = read_primitive(doc, 0, 0, r, stats);
    REQUIRE(g);
    const Geometry& geo = **g;
    CHECK(geo.vertex_count == 3);
    // (0,0,0), (0,1,0), (1,0,0): counter-clockwise seen from -Z, so the normal is -Z.
    CHECK(geo.normal == std::vector<float>{0, 0, -1, 0, 0, -1, 0, 0, -1});
    CHECK(stats.flat_normals_generated == 1);
}
