// GPU instancing: EXT_mesh_gpu_instancing (float and normalized-integer rotations, a parent
// transform, a mirroring scale) and meshes shared by plain nodes become instance records whose
// matrices match morph_reference.h's independent computation within 1e-6 (relative to the
// matrix entry's size); our 16x16 sample is one node of 256 instances; --flatten-instances bakes copies.
#include <catch2/catch.hpp>

#include <fstream>
#include <iostream>

#include "morph_reference.h"
#include "scratch_dir.h"
#include "test_gltf.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;
namespace fs = std::filesystem;

namespace {

vm::Mesh compile_path(const fs::path& in, const std::string& name, const Options& o = Options{}) {
    const fs::path out = fs::path(VERVE_BINARY_DIR) / ("instancing_" + name + ".vmesh");
    verve::diag::Reporter r;
    const auto result = run(in, out, o, std::nullopt, r);
    if (result.exit != verve::diag::ExitCode::Ok) r.print(std::cerr);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    auto mesh = vm::read(*bytes);
    REQUIRE(mesh);
    return std::move(*mesh);
}

// The largest difference between stored instance matrices and the reference's, each entry
// relative to max(1, |reference entry|) (float32 storage rounds large translations).
double matrix_error(const vm::Instance& inst, const reference::M4& m) {
    double worst = 0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            worst = std::max(worst, std::abs(inst.world[c * 4 + r] - m[r][c]) / std::max(1.0, std::abs(m[r][c])));
    return worst;
}

fs::path write_gltf(const nlohmann::json& j, const std::string& name) {
    const fs::path dir = verve::test_support::scratch_dir("gl_asset_gen_instancing");
    std::ofstream(dir / (name + ".gltf")) << j.dump();
    return dir / (name + ".gltf");
}

// The quad under a rotated parent, instanced by EXT_mesh_gpu_instancing: 5 instances, rotations as
// normalized SHORT quaternions, one negative scale.
nlohmann::json gpu_instanced_quad(bool float_rotation) {
    auto j = test::quad_document();
    test::Bin bin;
    bin.bytes = b64::decode(j["buffers"][0]["uri"].get<std::string>().substr(37));
    const std::vector<float> t{0, 0, 0, 2, 0, 0, 0, 3, 0, -1, -1, 5, 10.5f, 20.25f, -30};
    const std::vector<float> s{1, 1, 1, 2, 2, 2, -1, 1, 1, 1, 0.5f, 3, 1, 1, 1};
    std::vector<float> qf;
    for (int i = 0; i < 5; ++i) {
        const double a = 0.4 * i, l = std::sqrt(1.0 + 0.25 + 0.04);
        const double ax[3] = {1 / l, 0.5 / l, 0.2 / l};
        for (double c : ax) qf.push_back(static_cast<float>(std::sin(a / 2) * c));
        qf.push_back(static_cast<float>(std::cos(a / 2)));
    }
    std::vector<std::int16_t> qs;
    for (float v : qf) qs.push_back(static_cast<std::int16_t>(std::lround(v * 32767)));
    const auto ot = bin.append(t), os = bin.append(s), oq = float_rotation ? bin.append(qf) : bin.append(qs);
    j["buffers"][0] = {{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}};
    const int v0 = static_cast<int>(j["bufferViews"].size());
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", ot}, {"byteLength", 60}});
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", os}, {"byteLength", 60}});
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", oq}, {"byteLength", float_rotation ? 80 : 40}});
    const int a0 = static_cast<int>(j["accessors"].size());
    j["accessors"].push_back({{"bufferView", v0}, {"componentType", 5126}, {"count", 5}, {"type", "VEC3"}});
    j["accessors"].push_back({{"bufferView", v0 + 1}, {"componentType", 5126}, {"count", 5}, {"type", "VEC3"}});
    nlohmann::json rot = {
        {"bufferView", v0 + 2}, {"componentType", float_rotation ? 5126 : 5122}, {"count", 5}, {"type", "VEC4"}};
    if (!float_rotation) rot["normalized"] = true;
    j["accessors"].push_back(rot);
    j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    j["nodes"] = {
        {{"name", "Parent"}, {"rotation", {0, 0.3826834, 0, 0.9238795}}, {"translation", {1, 2, 3}}, {"children", {1}}},
        {{"name", "Quads"},
         {"mesh", 0},
         {"scale", {1, 1.5, 1}},
         {"extensions",
          {{"EXT_mesh_gpu_instancing",
            {{"attributes", {{"TRANSLATION", a0}, {"SCALE", a0 + 1}, {"ROTATION", a0 + 2}}}}}}}}};
    j["scenes"] = {{{"nodes", {0}}}};
    return j;
}

void check_gpu_quad(bool float_rotation) {
    const fs::path path = write_gltf(gpu_instanced_quad(float_rotation), float_rotation ? "quad_f" : "quad_s");
    const vm::Mesh mesh = compile_path(path, float_rotation ? "quad_f" : "quad_s");
    REQUIRE(mesh.nodes.size() == 1);
    const vm::Node& node = mesh.nodes[0];
    CHECK(node.name == "Quads");
    REQUIRE(node.instance_count == 5);
    const reference::Gltf g(path);
    const auto world = g.world_matrices();
    const auto ref = g.instance_matrices(1, world[1]);
    REQUIRE(ref.size() == 5);
    double worst = 0;
    for (std::size_t i = 0; i < 5; ++i) {
        const vm::Instance& inst = mesh.instances[node.first_instance + i];
        worst = std::max(worst, matrix_error(inst, ref[i]));
        CHECK(inst.source_node == 1);
        CHECK(((inst.flags & vm::kInstanceMirrored) != 0) == (reference::det3(ref[i]) < 0));
    }
    WARN("EXT_mesh_gpu_instancing quad (" << (float_rotation ? "float" : "normalized SHORT")
                                          << " rotations): worst relative matrix error " << worst);
    CHECK(worst <= 1e-6);
    CHECK((mesh.instances[node.first_instance + 2].flags & vm::kInstanceMirrored) != 0);  // scale x -1
    // The vertices stay in the mesh's space and carry the instanced variant bit.
    const vm::Submesh& s = mesh.submeshes[0];
    CHECK((s.variant_bits & vm::kVariantInstanced) != 0);
    const auto& p = s.attributes[0];
    for (std::size_t v = 0; v < s.vertex_count; ++v) CHECK(p[v * 3 + 2] == 0.0f);
    // The node's box holds every instance's vertices.
    for (const auto& m : ref)
        for (std::size_t v = 0; v < s.vertex_count; ++v) {
            const auto q = reference::point(m, {p[v * 3], p[v * 3 + 1], p[v * 3 + 2]});
            for (int k = 0; k < 3; ++k) {
                CHECK(q[k] >= node.aabb_min[k] - 1e-4);
                CHECK(q[k] <= node.aabb_max[k] + 1e-4);
            }
        }
}

}  // namespace

TEST_CASE("instancing: EXT_mesh_gpu_instancing with float rotations", "[instancing]") {
    check_gpu_quad(true);
}

TEST_CASE("instancing: EXT_mesh_gpu_instancing with normalized SHORT rotations", "[instancing]") {
    check_gpu_quad(false);
}

TEST_CASE("instancing: --flatten-instances bakes one node per EXT instance", "[instancing]") {
    const fs::path path = write_gltf(gpu_instanced_quad(true), "quad_flat");
    Options o;
    o.flatten_instances = true;
    o.keep_nodes = true;
    const vm::Mesh mesh = compile_path(path, "quad_flat", o);
    CHECK(mesh.nodes.size() == 5);
    CHECK(mesh.instances.empty());
    for (const auto& s : mesh.submeshes) CHECK((s.variant_bits & vm::kVariantInstanced) == 0);
    // Without --keep-nodes the five baked quads (small copies) merge into one node's submesh.
    o.keep_nodes = false;
    const vm::Mesh merged = compile_path(path, "quad_flat_merged", o);
    CHECK(merged.nodes.size() == 1);
    CHECK(merged.submeshes.size() == 1);
}

TEST_CASE("instancing: the 16x16 sample is one node of 256 instances matching the glTF's nodes", "[instancing]") {
    const fs::path path = fs::path(VERVE_SOURCE_DIR) / "sample-inputs/instanced_grid.gltf";
    const vm::Mesh mesh = compile_path(path, "grid");
    REQUIRE(mesh.nodes.size() == 1);
    REQUIRE(mesh.nodes[0].instance_count == 256);
    REQUIRE(mesh.instances.size() == 256);
    CHECK(mesh.nodes[0].name == "GridCube");
    const reference::Gltf g(path);
    const auto world = g.world_matrices();
    double worst = 0;
    std::vector<bool> seen(g.j["nodes"].size(), false);
    for (const auto& inst : mesh.instances) {
        REQUIRE(inst.source_node < seen.size());
        CHECK_FALSE(seen[inst.source_node]);
        seen[inst.source_node] = true;
        CHECK(g.j["nodes"][inst.source_node]["mesh"] == 0);
        worst = std::max(worst, matrix_error(inst, world[inst.source_node]));
    }
    WARN("instanced_grid: 256 instances, worst relative matrix error " << worst);
    CHECK(worst <= 1e-6);
    for (const auto& s : mesh.submeshes) CHECK((s.variant_bits & vm::kVariantInstanced) != 0);
    Options o;
    o.flatten_instances = true;
    o.keep_nodes = true;
    CHECK(compile_path(path, "grid_flat", o).nodes.size() == 256);
}

TEST_CASE("instancing: bad EXT_mesh_gpu_instancing accessors are errors at their pointer", "[instancing]") {
    auto j = gpu_instanced_quad(true);
    auto& attrs = j["nodes"][1]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"];
    {
        auto bad = j;
        bad["accessors"][attrs["SCALE"].get<int>()]["count"] = 4;
        verve::diag::Reporter r;
        auto doc = test::load_json(bad, r);
        if (doc) CHECK_FALSE(compile(*doc, Options{}, r));  // the validation pass or the compiler
        bool found = false;
        for (const auto& d : r.diagnostics())
            found = found || (d.code == "InstanceCountMismatch" &&
                              d.pointer.find("/nodes/1/extensions/EXT_mesh_gpu_instancing/attributes/") == 0);
        CHECK(found);
    }
    {
        auto bad = j;
        bad["nodes"][1]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"] = 99;
        verve::diag::Reporter r;
        auto doc = test::load_json(bad, r);
        if (doc) CHECK_FALSE(compile(*doc, Options{}, r));  // the validation pass or the compiler
        bool found = false;
        for (const auto& d : r.diagnostics()) found = found || d.code == "UNRESOLVED_REFERENCE";
        CHECK(found);
    }
}
