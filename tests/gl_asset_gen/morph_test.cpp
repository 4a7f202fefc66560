// Morph targets on a scene of ours: a morphed mesh of two primitives (one with normals, tangents and a
// normal map; one non-indexed without normals, so flat normals and generated deltas) under a rotated,
// translated parent and a mirrored, non-uniformly scaled child, and again under a plain node with
// other weights. Dense, sparse (no buffer view) and normalized-SHORT deltas. Compared with
// morph_reference.h's independent computation; plus the weld rules and the stage functions.
#include <catch2/catch.hpp>

#include <fstream>
#include <iostream>

#include "morph_check.h"
#include "scratch_dir.h"
#include "test_gltf.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/geometry/optimize.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/scene/morph.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;
namespace fs = std::filesystem;

namespace {

// The test scene as glTF JSON (buffers inline). `child_weights` / `plain_weights`: node.weights.
nlohmann::json morph_scene(const nlohmann::json& child_weights, const nlohmann::json& plain_weights) {
    test::Bin bin;
    std::vector<float> pos, nrm, tan, uv, d0p, d0n, d0t;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) {
            const float fx = static_cast<float>(x) - 1, fy = static_cast<float>(y) - 1;
            pos.insert(pos.end(), {fx, fy, 0.1f * fx * fy});
            const float l = std::sqrt(0.01f * fx * fx + 0.01f * fy * fy + 1);
            nrm.insert(nrm.end(), {-0.1f * fy / l, -0.1f * fx / l, 1 / l});
            const float tl = std::sqrt(1 + 0.01f * fy * fy);
            tan.insert(tan.end(), {1 / tl, 0, 0.1f * fy / tl, 1});
            uv.insert(uv.end(), {0.5f * (fx + 1), 0.5f * (1 - fy)});
            d0p.insert(d0p.end(), {0.05f * fy, 0, 0.3f - 0.1f * fx * fx});
            d0n.insert(d0n.end(), {0.2f * fx, -0.1f, -0.05f});
            d0t.insert(d0t.end(), {0, 0.1f * fx, -0.2f});
        }
    std::vector<std::uint16_t> idx;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) {
            const auto a = static_cast<std::uint16_t>(y * 3 + x);
            idx.insert(idx.end(), {a, static_cast<std::uint16_t>(a + 1), static_cast<std::uint16_t>(a + 4), a,
                                   static_cast<std::uint16_t>(a + 4), static_cast<std::uint16_t>(a + 3)});
        }
    const std::vector<std::uint8_t> sparse_idx{1, 4, 7, 0};  // u8, padded to 4 bytes
    const std::vector<float> sparse_val{0, 0, 0.4f, 0.1f, 0.1f, 0.5f, 0, -0.2f, 0.3f};
    std::vector<std::int16_t> d2n;  // normalized SHORT normal deltas
    for (int v = 0; v < 9; ++v) d2n.insert(d2n.end(), {static_cast<std::int16_t>(3000 * (v % 3 - 1)), 9000, -1234});
    d2n.push_back(0);  // pad to 4 bytes
    // Primitive 1: two non-indexed triangles without normals.
    const std::vector<float> fpos{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0.5f, 0, 1, 0};
    const std::vector<float> fd0{0, 0, 0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.5f, 0, 0, 0};
    const std::vector<float> fd2{0.1f, 0, 0, 0.1f, 0, 0, 0.1f, 0, 0.2f, 0, 0.1f, 0, 0, 0, 0, 0, 0.3f, 0};

    nlohmann::json views = nlohmann::json::array(), acc = nlohmann::json::array();
    auto view = [&](std::size_t offset, std::size_t length) {
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
        return static_cast<int>(views.size() - 1);
    };
    auto accessor = [&](nlohmann::json a) {
        acc.push_back(std::move(a));
        return static_cast<int>(acc.size() - 1);
    };
    auto floats = [&](const std::vector<float>& v, const char* type, std::size_t comps) {
        const int bv = view(bin.append(v), v.size() * 4);
        return accessor({{"bufferView", bv}, {"componentType", 5126}, {"count", v.size() / comps}, {"type", type}});
    };
    const int a_pos = floats(pos, "VEC3", 3);
    acc[static_cast<std::size_t>(a_pos)]["min"] = {-1, -1, -0.1};
    acc[static_cast<std::size_t>(a_pos)]["max"] = {1, 1, 0.1};
    const int a_nrm = floats(nrm, "VEC3", 3), a_tan = floats(tan, "VEC4", 4), a_uv = floats(uv, "VEC2", 2);
    const int a_idx = accessor({{"bufferView", view(bin.append(idx), idx.size() * 2)},
                                {"componentType", 5123},
                                {"count", idx.size()},
                                {"type", "SCALAR"}});
    const int a_d0p = floats(d0p, "VEC3", 3), a_d0n = floats(d0n, "VEC3", 3), a_d0t = floats(d0t, "VEC3", 3);
    const int si = view(bin.append(sparse_idx), 3), sv = view(bin.append(sparse_val), sparse_val.size() * 4);
    const int a_d1p = accessor({{"componentType", 5126},
                                {"count", 9},
                                {"type", "VEC3"},
                                {"sparse",
                                 {{"count", 3},
                                  {"indices", {{"bufferView", si}, {"componentType", 5121}}},
                                  {"values", {{"bufferView", sv}}}}}});
    const int a_d2n = accessor({{"bufferView", view(bin.append(d2n), 54)},
                                {"componentType", 5122},
                                {"normalized", true},
                                {"count", 9},
                                {"type", "VEC3"}});
    const int f_pos = floats(fpos, "VEC3", 3);
    acc[static_cast<std::size_t>(f_pos)]["min"] = {0, 0, 0};
    acc[static_cast<std::size_t>(f_pos)]["max"] = {1, 1, 0.5};
    const int f_d0 = floats(fd0, "VEC3", 3), f_d2 = floats(fd2, "VEC3", 3);

    // POSITION deltas need their bounds (glTF 2.0 section 3.7.2.2).
    auto bounds = [&](int a, const std::vector<float>& v) {
        std::vector<float> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
        for (std::size_t i = 0; i < v.size(); ++i)
            lo[i % 3] = std::min(lo[i % 3], v[i]), hi[i % 3] = std::max(hi[i % 3], v[i]);
        acc[static_cast<std::size_t>(a)]["min"] = lo;
        acc[static_cast<std::size_t>(a)]["max"] = hi;
    };
    bounds(a_d0p, d0p);
    std::vector<float> d1p(27, 0.0f);
    for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t c = 0; c < 3; ++c) d1p[sparse_idx[k] * 3 + c] = sparse_val[k * 3 + c];
    bounds(a_d1p, d1p);
    bounds(f_d0, fd0);
    bounds(f_d2, fd2);
    const double ql = std::sqrt(0.2 * 0.2 + 0.5 * 0.5 + 0.1 * 0.1 + 0.8 * 0.8);
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["extensionsUsed"] = {"KHR_mesh_quantization"};
    j["extensionsRequired"] = {"KHR_mesh_quantization"};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = views;
    j["accessors"] = acc;
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    j["materials"] = {{{"normalTexture", {{"index", 0}}}}};
    j["meshes"] = {
        {{"name", "Morphed"},
         {"weights", {0.25, 0.5, 0.75}},
         {"extras", {{"targetNames", {"lift", "pinch", "turn"}}}},
         {"primitives",
          {{{"attributes", {{"POSITION", a_pos}, {"NORMAL", a_nrm}, {"TANGENT", a_tan}, {"TEXCOORD_0", a_uv}}},
            {"indices", a_idx},
            {"material", 0},
            {"targets",
             {{{"POSITION", a_d0p}, {"NORMAL", a_d0n}, {"TANGENT", a_d0t}},
              {{"POSITION", a_d1p}},
              {{"NORMAL", a_d2n}}}}},
           {{"attributes", {{"POSITION", f_pos}}},
            {"targets", {{{"POSITION", f_d0}}, {{"POSITION", f_d2}}, {{"POSITION", f_d0}}}}}}}}};
    j["nodes"] = {
        {{"name", "Parent"},
         {"rotation", {0.2 / ql, 0.5 / ql, 0.1 / ql, 0.8 / ql}},
         {"translation", {1, 2, 3}},
         {"children", {1}}},
        {{"name", "Child"}, {"mesh", 0}, {"scale", {-1, 2, 0.5}}, {"translation", {0.5, 0, 0}}},
        {{"name", "Plain"}, {"mesh", 0}, {"matrix", {1, 0.2, 0, 0, 0, 1, 0, 0, 0.3, 0, 0.8, 0, -3, 0, 0, 1}}}};
    if (!child_weights.is_null()) j["nodes"][1]["weights"] = child_weights;
    if (!plain_weights.is_null()) j["nodes"][2]["weights"] = plain_weights;
    j["scenes"] = {{{"nodes", {0, 2}}}};
    j["scene"] = 0;
    return j;
}

struct Result {
    vm::Mesh mesh;
    CompileStats stats;
};

// Writes the scene as a .gltf file, compiles it to a .vmesh file and reads that back.
// `raw_geometry` false: at o's level (the coded atlas needs the compressed one).
Result compile_scene(const nlohmann::json& j, const std::string& name, Options o = Options{},
                     bool raw_geometry = true) {
    // Float32 streams: the deltas are matched to the reference's vertices by position, at 1e-5 of
    // the diagonal; compact geometry's own error is checked in geometry_encode_test.cpp.
    if (raw_geometry) o.geometry.level = GeometryLevel::Raw;
    const fs::path dir = verve::test_support::scratch_dir("gl_asset_gen_morph");
    std::ofstream(dir / (name + ".gltf")) << j.dump();
    verve::diag::Reporter r;
    const auto result = run(dir / (name + ".gltf"), dir / (name + ".vmesh"), o, dir / (name + ".json"), r);
    if (result.exit != verve::diag::ExitCode::Ok) r.print(std::cerr);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    auto bytes = verve::fmt::read_file(dir / (name + ".vmesh"));
    REQUIRE(bytes);
    auto mesh = vm::read(*bytes);
    REQUIRE(mesh);
    return {std::move(*mesh), result.stats};
}

std::vector<std::vector<double>> weights3() {
    return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {0.25, 0.5, 0.75}, {-0.5, 0.8, 1.3}};
}

void check_scene(vm::MorphEncoding encoding, double tolerance) {
    const nlohmann::json child_w = {1, 0, 0.5};
    const auto j = morph_scene(child_w, nullptr);
    Options o;
    o.morph_precision = encoding == vm::MorphEncoding::Rgba32f ? MorphPrecision::F32 : MorphPrecision::F16;
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_morph";
    const std::string name = std::string("scene_") + std::string(vm::morph_encoding_name(encoding));
    const Result res = compile_scene(j, name, o);
    const vm::Mesh& mesh = res.mesh;
    const reference::Gltf g(dir / (name + ".gltf"));
    const auto world = g.world_matrices();
    std::vector<reference::MorphPrimitive> ref;
    for (const auto& p : g.j["meshes"][0]["primitives"]) ref.emplace_back(g, p);

    // Two baked nodes (their weights differ, so they are not instances of one another), each
    // with its own table of 3 targets.
    REQUIRE(mesh.nodes.size() == 2);
    REQUIRE(mesh.instances.empty());
    REQUIRE(mesh.morph.targets.size() == 6);
    CHECK(mesh.morph.encoding == encoding);
    const std::vector<float> child{1, 0, 0.5}, plain{0.25f, 0.5f, 0.75f};
    for (std::size_t t = 0; t < 3; ++t) {
        CHECK(mesh.morph.targets[t].name == std::vector<std::string>{"lift", "pinch", "turn"}[t]);
        CHECK(mesh.morph.targets[t + 3].name == mesh.morph.targets[t].name);
        CHECK(mesh.morph.targets[t].default_weight == child[t]);      // node.weights
        CHECK(mesh.morph.targets[t + 3].default_weight == plain[t]);  // mesh.weights
    }
    for (std::size_t n = 0; n < 2; ++n) {
        const vm::Node& node = mesh.nodes[n];
        const reference::M4& m = world[n == 0 ? 1 : 2];
        INFO("node " << node.name);
        REQUIRE(node.submesh_count == 2);
        const double diag = morph_check::diagonal({&ref[0], &ref[1]}, m);
        for (std::size_t p = 0; p < 2; ++p) {
            const vm::Submesh& s = mesh.submeshes[node.first_submesh + p];
            INFO("primitive " << p);
            CHECK(s.morph_first_target == 3 * n);
            CHECK(s.morph_target_count == 3);
            // Tangents: kept ones (primitive 0, with glTF deltas) and none on the unmapped primitive 1.
            CHECK(s.morph_texels_per_vertex == (p == 0 ? 3u : 2u));
            const auto e = morph_check::compare(mesh, s, ref[p], m, weights3(), diag);
            CHECK(e.unmatched == 0);
            CHECK(e.position <= tolerance * diag);
            CHECK(e.normal <= tolerance);
            CHECK(e.tangent <= tolerance);
            // The AABB holds every shape with weights in [0, 1].
            for (const auto& w : std::vector<std::vector<double>>{{1, 1, 1}, {1, 0, 0}, {0, 1, 1}})
                for (std::size_t v = 0; v < s.vertex_count; ++v) {
                    const auto c = morph_check::morphed(mesh, s, v, w);
                    for (int k = 0; k < 3; ++k) {
                        CHECK(c.p[k] >= node.aabb_min[k] - 1e-5);
                        CHECK(c.p[k] <= node.aabb_max[k] + 1e-5);
                    }
                }
            // The mirrored child keeps front faces: the winding agrees with the flat normal at weight 1.
            if (p == 1) {
                const std::vector<double> w{1, 0, 0};
                for (std::size_t k = 0; k < s.indices.size(); k += 3) {
                    const auto a = morph_check::morphed(mesh, s, s.indices[k], w),
                               b = morph_check::morphed(mesh, s, s.indices[k + 1], w),
                               c = morph_check::morphed(mesh, s, s.indices[k + 2], w);
                    const reference::V3 e1{b.p[0] - a.p[0], b.p[1] - a.p[1], b.p[2] - a.p[2]},
                        e2{c.p[0] - a.p[0], c.p[1] - a.p[1], c.p[2] - a.p[2]};
                    const reference::V3 gn{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                           e1[0] * e2[1] - e1[1] * e2[0]};
                    CHECK(gn[0] * a.n[0] + gn[1] * a.n[1] + gn[2] * a.n[2] > 0);
                }
            }
        }
    }
    CHECK(reference::det3(world[1]) < 0);  // the child is mirrored
    CHECK(res.stats.mirrored_nodes == 1);
}

}  // namespace

TEST_CASE("morph: rotated, translated and mirrored nodes bake deltas exactly (RGBA32F)", "[morph]") {
    check_scene(vm::MorphEncoding::Rgba32f, 1e-5);
}

TEST_CASE("morph: the same scene in RGBA16F within 1e-3", "[morph]") {
    check_scene(vm::MorphEncoding::Rgba16f, 1e-3);
}

// The scene `j` compiled exactly (--geometry raw --morph-precision f32) and at the defaults
// (int16-meshopt), every coded delta checked against the exact one: positions within 1e-4 of
// the scene diagonal (divided by `stretch`, the instance matrices' norm, for mesh-space deltas),
// normals within 1 degree, tangents within 2; each record's max_error is its largest error.
void check_coded(const nlohmann::json& j, const std::string& name, double stretch = 1) {
    Options exact_options;
    exact_options.morph_precision = MorphPrecision::F32;
    const Result exact = compile_scene(j, name + "_exact", exact_options);
    const Result coded = compile_scene(j, name + "_coded", Options{}, false);
    double diag = 0;
    {
        std::ifstream f(fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_morph" / (name + "_coded.json"));
        const auto report = nlohmann::json::parse(f);
        REQUIRE(report["morph"]["encoding"] == "int16-meshopt");
        diag = report["geometry"]["scene_diagonal"].get<double>();
        CHECK(report["morph"]["max_position_error_of_diagonal"].get<double>() <= 1e-4);
        CHECK(report["morph"]["bits"]["position"][1].get<int>() <= 16);
        CHECK(report["morph"]["max_normal_error_degrees"].get<double>() <= 1.0);
    }
    const auto e = morph_check::coded_errors(exact.mesh, coded.mesh);
    WARN(name << ": coded morph errors " << e.position << " (" << e.position * stretch / diag << " of the diagonal), "
              << e.normal_degrees << " deg normals, " << e.tangent_degrees << " deg tangents");
    CHECK(e.position * stretch <= 1e-4 * diag);
    CHECK(e.normal_degrees <= 1.0);
    CHECK(e.tangent_degrees <= 2.0);
    for (std::size_t r = 0; r < e.record_position.size(); ++r)
        CHECK(coded.mesh.morph.targets[r].max_error == Approx(e.record_position[r]).epsilon(1e-6).margin(1e-12));
    // The node boxes are those of the exact deltas: stored ones never overshoot them.
    for (std::size_t n = 0; n < exact.mesh.nodes.size(); ++n) {
        CHECK(exact.mesh.nodes[n].aabb_min == coded.mesh.nodes[n].aabb_min);
        CHECK(exact.mesh.nodes[n].aabb_max == coded.mesh.nodes[n].aabb_max);
    }
}

TEST_CASE("morph: nodes with equal weights share one instanced node, deltas stay in mesh space", "[morph]") {
    const nlohmann::json w = {0.1, 0.2, 0.3};
    const Result res = compile_scene(morph_scene(w, w), "instanced");
    const vm::Mesh& mesh = res.mesh;
    REQUIRE(mesh.nodes.size() == 1);
    REQUIRE(mesh.nodes[0].instance_count == 2);
    REQUIRE(mesh.morph.targets.size() == 3);
    CHECK(mesh.morph.targets[2].default_weight == 0.3f);
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_morph";
    const reference::Gltf g(dir / "instanced.gltf");
    const auto world = g.world_matrices();
    for (std::size_t p = 0; p < 2; ++p) {
        const vm::Submesh& s = mesh.submeshes[p];
        CHECK((s.variant_bits & (vm::kVariantInstanced | vm::kVariantMorph)) ==
              (vm::kVariantInstanced | vm::kVariantMorph));
        const reference::MorphPrimitive ref(g, g.j["meshes"][0]["primitives"][p]);
        const auto e = morph_check::compare(mesh, s, ref, reference::identity(), weights3(), 2.0);
        CHECK(e.unmatched == 0);
        CHECK(e.position <= 2e-3);
        CHECK(e.normal <= 1e-3);
    }
    // Instance 0 is the mirrored child (scene order), with its flag.
    CHECK(mesh.instances[mesh.nodes[0].first_instance].source_node == 1);
    CHECK((mesh.instances[mesh.nodes[0].first_instance].flags & vm::kInstanceMirrored) != 0);
    CHECK(mesh.instances[mesh.nodes[0].first_instance + 1].flags == 0);
    (void)world;
}

TEST_CASE("morph: the report lists each target with its quantisation error", "[morph]") {
    Options raw;
    raw.geometry.level = GeometryLevel::Raw;
    (void)compile_scene(morph_scene(nullptr, nullptr), "report", raw);
    std::ifstream f(fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_morph" / "report.json");
    const auto j = nlohmann::json::parse(f);
    REQUIRE(j["morph"]["encoding"] == "rgba16f");
    REQUIRE(j["morph"]["targets"].size() == 3);  // one instanced node: one table
    CHECK(j["morph"]["targets"][0]["name"] == "lift");
    CHECK(j["morph"]["targets"][0]["max_error"].get<double>() > 0);
    CHECK(j["morph"]["targets"][0]["max_error"].get<double>() < 1e-3);
    CHECK(j["morph"]["width"].get<int>() <= 2048);
}

TEST_CASE("morph: the atlas wraps rows at --morph-atlas-width", "[morph]") {
    Options o;
    o.morph_atlas_width = 7;
    const Result res = compile_scene(morph_scene(nullptr, nullptr), "narrow", o);
    CHECK(res.mesh.morph.width == 7);
    std::uint64_t texels = 0;
    for (const auto& s : res.mesh.submeshes)
        texels += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
    CHECK(res.mesh.morph.height == (texels + 6) / 7);
}

TEST_CASE("morph: a weight count that disagrees with the targets is an error at its pointer", "[morph]") {
    auto j = morph_scene(nlohmann::json{1, 2}, nullptr);
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    if (doc) CHECK_FALSE(compile(*doc, Options{}, r));  // the validation pass or the compiler
    bool found = false;
    for (const auto& d : r.diagnostics())
        found = found || (d.code == "NODE_WEIGHTS_INVALID" && d.pointer == "/nodes/1/weights");
    CHECK(found);
}

TEST_CASE("morph: welding merges vertices only when their deltas match too", "[morph][optimize]") {
    // Four vertices: 0 and 1 equal with equal deltas, 2 and 3 equal with different deltas.
    Geometry g;
    g.vertex_count = 4;
    g.position = {0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0};
    g.normal = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    g.indices = {0, 2, 3, 1, 2, 3};
    g.targets.resize(1);
    g.targets[0].position = {0, 0, 1, 0, 0, 1, 0, 0, 2, 0, 0, 3};
    OptimizeStats stats;
    optimize(g, true, stats);
    CHECK(g.vertex_count == 3);
    CHECK(stats.vertices_merged == 1);
    // Every surviving vertex keeps the delta it came with.
    for (std::size_t v = 0; v < g.vertex_count; ++v) {
        if (g.position[v * 3] == 0)
            CHECK(g.targets[0].position[v * 3 + 2] == 1.0f);
        else
            CHECK((g.targets[0].position[v * 3 + 2] == 2.0f || g.targets[0].position[v * 3 + 2] == 3.0f));
    }
}

TEST_CASE("morph: baking takes the linear part, and normal deltas are not renormalised", "[morph]") {
    Geometry g;
    g.vertex_count = 1;
    g.position = {0, 0, 0};
    g.normal = {0, 0, 1};
    g.indices = {};
    g.targets.resize(1);
    g.targets[0].position = {1, 0, 0};
    g.targets[0].normal = {0.1f, 0, 0};
    Mat4 m = kIdentity;
    m[0] = 2;    // scale x by 2
    m[10] = 4;   // scale z by 4
    m[12] = 10;  // translate
    const BakeTransform t = make_bake_transform(m);
    bake_morph_targets(g, t);
    CHECK(g.targets[0].position[0] == 2.0f);  // no translation
    // N = cof(M) = diag(4, 8, 2); |N n| = 2 for n = +Z; dn' = N dn / 2 = (0.2, 0, 0): not unit.
    CHECK(g.targets[0].normal[0] == Approx(0.2f));
    CHECK(g.targets[0].normal[2] == 0.0f);
}

TEST_CASE("morph: a baked delta beyond float16's range is an error with RGBA16F, stored with RGBA32F", "[morph]") {
    // The plain node scaled by 1e5: its position deltas (up to 0.6) become 6e4..1e5 after baking.
    auto j = morph_scene(nlohmann::json{1, 0, 0.5}, nullptr);
    j["nodes"][2].erase("matrix");
    j["nodes"][2]["scale"] = {2e5, 2e5, 2e5};
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    Options raw;
    raw.geometry.level = GeometryLevel::Raw;
    CHECK_FALSE(compile(*doc, raw, r));
    bool found = false;
    for (const auto& d : r.diagnostics()) found = found || d.code == "MorphDeltaOutOfRange";
    CHECK(found);
    Options f32;
    f32.morph_precision = MorphPrecision::F32;
    verve::diag::Reporter r32;
    const auto c = compile(*doc, f32, r32);
    REQUIRE(c);
    CHECK(c->mesh.morph.encoding == vm::MorphEncoding::Rgba32f);
}

TEST_CASE("morph: the default codes the atlas (int16-meshopt) within its budgets, against the exact deltas",
          "[morph]") {
    check_coded(morph_scene(nlohmann::json{1, 0, 0.5}, nullptr), "coded");
}

TEST_CASE("morph: instanced mesh-space deltas are coded within the world budget", "[morph]") {
    // Two instances of one mesh (equal weights); the plain node's matrix stretches by up to ~1.3.
    const nlohmann::json w = {0.1, 0.2, 0.3};
    const Result res = compile_scene(morph_scene(w, w), "coded_instanced_probe", Options{}, false);
    REQUIRE(res.mesh.nodes[0].instance_count == 2);
    double stretch = 0;
    for (const auto& inst : res.mesh.instances) {
        double f = 0;
        for (std::size_t c = 0; c < 3; ++c)
            for (std::size_t r = 0; r < 3; ++r) f += double{inst.world[c * 4 + r]} * inst.world[c * 4 + r];
        stretch = std::max(stretch, std::sqrt(f));
    }
    check_coded(morph_scene(w, w), "coded_instanced", stretch);
}

TEST_CASE("morph: deltas 1000 times the mesh (stiff) are coded within 1e-4 of the diagonal", "[morph]") {
    // One small triangle whose target moves it 1000 units away and stretches it: the scene
    // diagonal (which holds every shape) is the deltas' scale, and 16-bit codes still meet it.
    test::Bin bin;
    const std::vector<float> pos{0, 0, 0, 1, 0, 0, 0, 1, 0}, d{1000, 0, 0, 1000, 3, -2, 1001, 500, 0.5f};
    const std::size_t p_at = bin.append(pos), d_at = bin.append(d);
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", p_at}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", d_at}, {"byteLength", 36}}};
    j["accessors"] = {{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", 3},
                       {"type", "VEC3"},
                       {"min", {0, 0, 0}},
                       {"max", {1, 1, 0}}},
                      {{"bufferView", 1},
                       {"componentType", 5126},
                       {"count", 3},
                       {"type", "VEC3"},
                       {"min", {1000, 0, -2}},
                       {"max", {1001, 500, 0.5}}}};
    j["meshes"] = {
        {{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"targets", {{{"POSITION", 1}}}}}}}, {"weights", {0.5}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    check_coded(j, "coded_stiff");
}

TEST_CASE("morph: the report of a coded atlas lists its encoding, bits and errors", "[morph]") {
    (void)compile_scene(morph_scene(nullptr, nullptr), "coded_report", Options{}, false);
    std::ifstream f(fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_morph" / "coded_report.json");
    const auto j = nlohmann::json::parse(f)["morph"];
    CHECK(j["encoding"] == "int16-meshopt");
    for (const char* k : {"position", "normal", "tangent"}) CHECK(j["bits"][k].size() == 2);
    CHECK(j["bits"]["position"][0].get<int>() >= 1);
    CHECK(j["max_position_error_of_diagonal"].get<double>() > 0);
    CHECK(j["max_tangent_error_degrees"].get<double>() <= 2.0);
    CHECK(j["targets"][0]["bits"].size() == 3);
}
