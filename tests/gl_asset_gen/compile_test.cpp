#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "scratch_dir.h"
#include "test_gltf.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;

namespace {

Compiled compile_json(const nlohmann::json& j, verve::diag::Reporter& r, Options o = {}) {
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    auto c = compile(*doc, o, r);
    if (!c) r.print(std::cerr);
    REQUIRE(c);
    return std::move(*c);
}

// Options with the reorder and instancing choices set, everything else at its default (a helper,
// since GCC 12 warns about every field a designated initializer leaves out).
Options with(bool optimize, bool flatten_instances) {
    Options o;
    o.optimize = optimize;
    o.flatten_instances = flatten_instances;
    return o;
}

nlohmann::json with_normal_map(nlohmann::json j) {
    j["materials"] = {{{"normalTexture", {{"index", 0}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    return j;
}

std::filesystem::path temp_dir() {
    return verve::test_support::scratch_dir("gl_asset_gen_test_tmp");
}

}  // namespace

TEST_CASE("a normal-mapped quad gets MikkTSpace tangents and the normal_map variant", "[compile]") {
    verve::diag::Reporter r;
    const auto c = compile_json(with_normal_map(test::quad_document({}, 0)), r);
    REQUIRE(c.mesh.submeshes.size() == 1);
    const auto& s = c.mesh.submeshes[0];
    CHECK(s.variant_bits == (vm::kVariantPbr | vm::kVariantNormalMap));
    CHECK(s.index_type == vm::IndexType::U16);
    const auto& t = s.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)];
    REQUIRE(t.size() == 4 * s.vertex_count);
    CHECK(t[0] == Approx(1));
    CHECK(t[3] == 1.0f);
    CHECK(c.stats.tangents_generated == 1);
    CHECK(c.mesh.textures.size() == 1);
    CHECK_FALSE(c.mesh.textures[0].srgb);
}

TEST_CASE("without a normal map there are no tangents and no uv0", "[compile]") {
    verve::diag::Reporter r;
    const auto c = compile_json(test::quad_document(), r);
    const auto& s = c.mesh.submeshes[0];
    CHECK(s.variant_bits == vm::kVariantPbr);
    CHECK(s.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)].empty());
    CHECK(s.attributes[static_cast<std::size_t>(vm::Attribute::Uv0)].empty());
    CHECK(c.mesh.nodes.size() == 1);
    CHECK(c.mesh.nodes[0].aabb_max == std::array<float, 3>{1, 1, 0});
}

TEST_CASE("a mirrored node: world positions, flipped winding, flipped handedness", "[compile]") {
    verve::diag::Reporter r;
    const auto c =
        compile_json(with_normal_map(test::quad_document({{"scale", {-1, 1, 1}}}, 0)), r, with(false, false));
    const auto& s = c.mesh.submeshes[0];
    const auto& p = s.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
    const auto& n = s.attributes[static_cast<std::size_t>(vm::Attribute::Normal)];
    const auto& t = s.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)];
    for (std::size_t k = 0; k < s.indices.size(); k += 3) {
        const float* a = &p[s.indices[k] * 3];
        const float* b = &p[s.indices[k + 1] * 3];
        const float* d = &p[s.indices[k + 2] * 3];
        const double cz = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
        CHECK(cz * n[s.indices[k] * 3 + 2] > 0);  // front-facing along the baked normal
    }
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        CHECK(p[v * 3] <= 0);
        CHECK(t[v * 4] == Approx(-1));
        CHECK(t[v * 4 + 3] == -1.0f);
    }
    CHECK(c.stats.mirrored_nodes == 1);
}

TEST_CASE("a mesh used by two nodes becomes two instances, --flatten-instances bakes two copies", "[compile]") {
    auto j = test::quad_document();
    j["nodes"] = {{{"mesh", 0}, {"name", "a"}}, {{"mesh", 0}, {"name", "b"}, {"translation", {5, 0, 0}}}};
    j["scenes"] = {{{"nodes", {0, 1}}}};
    verve::diag::Reporter r;
    const auto c = compile_json(j, r);
    REQUIRE(c.mesh.nodes.size() == 1);
    CHECK(c.mesh.nodes[0].instance_count == 2);
    CHECK(c.mesh.instances[1].world[12] == 5.0f);
    CHECK(c.mesh.nodes[0].aabb_max[0] == 6.0f);  // over both instances
    CHECK(c.stats.flattened_copies == 0);
    verve::diag::Reporter quiet;
    Options keep_nodes = with(true, true);
    keep_nodes.keep_nodes = true;  // the copies' nodes are what this test is about
    const auto flat = compile_json(j, quiet, keep_nodes);
    REQUIRE(flat.mesh.nodes.size() == 2);
    CHECK(flat.mesh.nodes[1].name == "b");
    CHECK(flat.mesh.nodes[1].aabb_min[0] == 5.0f);
    CHECK(flat.mesh.instances.empty());
    CHECK(flat.stats.flattened_copies == 1);
}

TEST_CASE("zero scale compiles with a warning and finite data", "[compile]") {
    verve::diag::Reporter r;
    const auto c = compile_json(test::quad_document({{"scale", {0, 0, 0}}}), r);
    bool warned = false;
    for (const auto& d : r.diagnostics()) warned = warned || d.code == "DegenerateTransform";
    CHECK(warned);
    CHECK(c.stats.degenerate_nodes == 1);
}

TEST_CASE("run: exit codes, atomic output, report", "[compile]") {
    const auto dir = temp_dir();
    const auto out = dir / "out.vmesh";
    const auto report = dir / "report.json";
    std::filesystem::remove(out);
    verve::diag::Reporter r1;
    CHECK(run(dir / "missing.gltf", out, {}, std::nullopt, r1).exit == verve::diag::ExitCode::Io);
    CHECK_FALSE(std::filesystem::exists(out));

    const auto good = dir / "good.gltf";
    std::ofstream(good) << test::quad_document().dump();
    verve::diag::Reporter r2;
    const auto ok = run(good, out, {}, report, r2);
    CHECK(ok.exit == verve::diag::ExitCode::Ok);
    REQUIRE(std::filesystem::exists(out));
    const auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    auto back = vm::read(*bytes);
    REQUIRE(back);
    CHECK(back->submeshes.size() == 1);
    CHECK(back->provenance.generator == "gl_asset_gen");
    const auto rep = nlohmann::json::parse(std::ifstream(report));
    CHECK(rep["exit_code"] == 0);
    CHECK(rep["input"] == "good.gltf");
    CHECK(rep["stats"]["triangles_out"] == 2);

    // An invalid input leaves the previous output untouched.
    auto bad_json = test::quad_document({}, 0);
    bad_json["materials"] = {{{"emissiveTexture", {{"index", 3}}}}};
    const auto bad = dir / "bad.gltf";
    std::ofstream(bad) << bad_json.dump();
    verve::diag::Reporter r3;
    CHECK(run(bad, out, {}, report, r3).exit == verve::diag::ExitCode::InvalidInput);
    const auto after = verve::fmt::read_file(out);
    REQUIRE(after);
    CHECK(*after == *bytes);
    const auto rep3 = nlohmann::json::parse(std::ifstream(report));
    CHECK(rep3["exit_code"] == 1);
    CHECK(rep3["diagnostics"][0]["code"] == "BadTexIndex");
    CHECK(rep3["diagnostics"][0]["pointer"] == "/materials/0/emissiveTexture/index");
}

TEST_CASE("KHR_mesh_quantization: integer positions, normalized byte normals and texcoords", "[compile]") {
    test::Bin bin;
    const auto op = bin.append(std::vector<std::int16_t>{0, 0, 0, 0, 100, 0, 0, 0, 100, 100, 0, 0, 0, 100, 0, 0});
    const auto on = bin.append(std::vector<std::int8_t>{0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0});
    const auto ou = bin.append(std::vector<std::uint8_t>{0, 255, 255, 255, 255, 0, 0, 0});
    const auto oi = bin.append(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3});
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["extensionsUsed"] = {"KHR_mesh_quantization"};
    j["extensionsRequired"] = {"KHR_mesh_quantization"};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", 32}, {"byteStride", 8}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", 16}, {"byteStride", 4}},
                        {{"buffer", 0}, {"byteOffset", ou}, {"byteLength", 8}},
                        {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", 6}}};
    j["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5122}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5120}, {"normalized", true}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5121}, {"normalized", true}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 3}, {"componentType", 5121}, {"count", 6}, {"type", "SCALAR"}}};
    j["meshes"] = {
        {{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}}}}}};
    j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    j["nodes"] = {{{"mesh", 0}, {"scale", {0.01, 0.01, 0.01}}}};  // the dequantisation transform
    j["scenes"] = {{{"nodes", {0}}}};
    verve::diag::Reporter r;
    const auto c = compile_json(j, r);
    const auto& s = c.mesh.submeshes[0];
    CHECK(c.mesh.nodes[0].aabb_max == std::array<float, 3>{1, 1, 0});
    for (float v : s.attributes[static_cast<std::size_t>(vm::Attribute::Normal)]) CHECK((v == 0.0f || v == 1.0f));
    const auto& uv = s.attributes[static_cast<std::size_t>(vm::Attribute::Uv0)];
    for (float v : uv) CHECK((v == 0.0f || v == 1.0f));
}

TEST_CASE("a shared KHR_texture_transform is baked into the UVs", "[compile]") {
    auto j = test::quad_document({}, 0);
    j["extensionsUsed"] = {"KHR_texture_transform"};
    nlohmann::json tt = {{"offset", {0.5, 0.25}}, {"scale", {2, 2}}};
    nlohmann::json info = {{"index", 0}};
    info["extensions"]["KHR_texture_transform"] = tt;
    nlohmann::json mat;
    mat["pbrMetallicRoughness"]["baseColorTexture"] = info;
    j["materials"] = nlohmann::json::array({mat});
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    verve::diag::Reporter r;
    const auto c = compile_json(j, r, with(false, false));
    const auto& s = c.mesh.submeshes[0];
    const auto& uv = s.attributes[static_cast<std::size_t>(vm::Attribute::Uv0)];
    const auto& p = s.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        // Source uv = (x, 1 - y); baked: 2 uv + (0.5, 0.25).
        CHECK(uv[v * 2] == Approx(2 * p[v * 3] + 0.5));
        CHECK(uv[v * 2 + 1] == Approx(2 * (1 - p[v * 3 + 1]) + 0.25));
    }
    CHECK(c.mesh.materials[0].slots[0].matrix == std::array<float, 6>{1, 0, 0, 1, 0, 0});
    CHECK(c.stats.uv_transforms_baked == 1);
}

TEST_CASE("the same input gives the same bytes", "[compile]") {
    auto j = with_normal_map(test::quad_document({{"rotation", {0, 0.3826834, 0, 0.9238795}}}, 0));
    j["nodes"].push_back({{"mesh", 0}, {"translation", {2, 0, 0}}});
    j["scenes"][0]["nodes"].push_back(1);
    std::vector<std::uint8_t> first;
    for (int run = 0; run < 3; ++run) {
        verve::diag::Reporter r;
        const auto c = compile_json(j, r);
        auto bytes = vm::write(c.mesh);
        REQUIRE(bytes);
        if (run == 0) first = *bytes;
        CHECK(*bytes == first);
    }
}

TEST_CASE("identical images are stored once, images nothing samples are left out", "[compile]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 1}}}}},
         {"occlusionTexture", {{"index", 2}}},
         {"emissiveTexture", {{"index", 3}}}}};
    // Images 0 and 1 hold the same bytes; image 2 is referenced by no material.
    j["images"] = {{{"uri", test::kPngDataUri}}, {{"uri", test::kPngDataUri}}, {{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}, {{"source", 1}}, {{"source", 0}}, {{"source", 1}}, {{"source", 2}}};
    verve::diag::Reporter r;
    const auto c = compile_json(j, r);
    const auto& s = c.mesh.submeshes[0];
    // base and emissive (sRGB) share one texture, metallic-roughness and occlusion (linear) another.
    CHECK(c.mesh.textures.size() == 2);
    CHECK(s.textures[0] == s.textures[3]);
    CHECK(s.textures[1] == s.textures[4]);
    CHECK(s.textures[0] != s.textures[1]);
    CHECK(c.stats.textures.deduplicated == 2);
    CHECK(c.stats.textures.images_unused == 1);  // image 2
    CHECK(c.stats.textures.source_bytes == test::png_bytes().size());
    CHECK(s.variant_bits == (vm::kVariantPbr | vm::kVariantEmissive));
}
