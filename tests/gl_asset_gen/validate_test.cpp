#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/validate.h"

using namespace verve::gl_asset_gen;

namespace {

std::vector<verve::diag::Diagnostic> errors_of(const nlohmann::json& j) {
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    validate(*doc, r);
    std::vector<verve::diag::Diagnostic> out;
    for (const auto& d : r.diagnostics()) {
        if (d.severity == verve::diag::Severity::Error) out.push_back(d);
    }
    return out;
}

}  // namespace

TEST_CASE("BadTexIndex names the textureInfo and the texture count", "[validate]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {{{"normalTexture", {{"index", 7}}},
                       {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}, {{"source", 0}}, {{"source", 0}}};
    const auto e = errors_of(j);
    REQUIRE(e.size() == 1);
    CHECK(e[0].code == "BadTexIndex");
    CHECK(e[0].pointer == "/materials/0/normalTexture/index");
    CHECK(
        verve::diag::format(e[0]) ==
        "test.gltf: error[BadTexIndex]: /materials/0/normalTexture/index is 7, but the asset has 3 textures");
}

TEST_CASE("texture sources and samplers out of range are BadTexIndex", "[validate]") {
    auto j = test::quad_document();
    j["textures"] = {{{"source", 2}, {"sampler", 1}}};
    const auto e = errors_of(j);
    REQUIRE(e.size() == 2);
    CHECK(e[0].pointer == "/textures/0/source");
    CHECK(e[1].pointer == "/textures/0/sampler");
}

TEST_CASE("a material needing a texcoord set the primitive lacks is an error", "[validate]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {{{"occlusionTexture", {{"index", 0}, {"texCoord", 1}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    const auto e = errors_of(j);
    REQUIRE(e.size() == 1);
    CHECK(e[0].code == "MissingTexCoord");
    CHECK(e[0].pointer == "/meshes/0/primitives/0/attributes");
}

TEST_CASE("required extensions: supported ones pass, others are errors", "[validate]") {
    auto j = test::quad_document();
    j["extensionsUsed"] = {"KHR_mesh_quantization", "KHR_materials_sheen"};
    j["extensionsRequired"] = {"KHR_mesh_quantization"};
    CHECK(errors_of(j).empty());
    j["extensionsRequired"] = {"KHR_mesh_quantization", "KHR_materials_sheen"};
    const std::string text = j.dump();
    verve::diag::Reporter r;
    CHECK_FALSE(preflight(std::vector<std::uint8_t>(text.begin(), text.end()), "t.gltf", r));
    REQUIRE(r.diagnostics().size() == 1);
    CHECK(r.diagnostics()[0].code == "UNSUPPORTED_EXTENSION");
    CHECK(r.diagnostics()[0].pointer == "/extensionsRequired/1");
}

TEST_CASE("node loops and shared children are rejected", "[validate]") {
    auto j = test::quad_document();
    j["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
    j["scenes"] = {{{"nodes", nlohmann::json::array()}}};
    bool loop = false;
    for (const auto& d : errors_of(j)) loop = loop || d.code == "NODE_LOOP";
    CHECK(loop);
    j["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0, 1}}}};
    const auto e = errors_of(j);
    REQUIRE(e.size() == 1);
    CHECK(e[0].code == "NODE_PARENT_OVERRIDE");
    CHECK(e[0].pointer == "/nodes/1/children/0");
}

TEST_CASE("an image buffer view beyond its buffer is refused before parsing", "[validate]") {
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", 16}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 8}, {"byteLength", 4096}}};
    j["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
    const std::string text = j.dump();
    verve::diag::Reporter r;
    CHECK_FALSE(preflight(std::vector<std::uint8_t>(text.begin(), text.end()), "t.gltf", r));
    REQUIRE(r.diagnostics().size() == 1);
    CHECK(r.diagnostics()[0].code == "BUFFER_VIEW_TOO_LONG");
    CHECK(r.diagnostics()[0].pointer == "/bufferViews/0");
}
