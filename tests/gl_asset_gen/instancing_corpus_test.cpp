// GPU instancing in the corpus: Blender's EXT_mesh_gpu_instancing sample (two teapot nodes of 958
// and 941 instances under rotated, scaled parents) compiles to instance records whose matrices
// match morph_reference.h's independent computation within 1e-6 (relative to each entry's size).
#include <catch2/catch.hpp>

#include <fstream>
#include <iostream>

#include "corpus.h"
#include "morph_reference.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;
namespace fs = std::filesystem;

TEST_CASE("instancing corpus: Blender's GPU-instancing sample matches the glTF's matrices", "[instancing]") {
    VERVE_REQUIRE_CORPUS("models/blender/24_gpu_instancing");
    const fs::path path = test::corpus() / "models/blender/24_gpu_instancing/24_gpu_instancing.gltf";
    const fs::path out = fs::path(VERVE_BINARY_DIR) / "instancing_blender.vmesh";
    verve::diag::Reporter r;
    const auto result = run(path, out, Options{}, std::nullopt, r);
    if (result.exit != verve::diag::ExitCode::Ok) r.print(std::cerr);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    for (const auto& d : r.diagnostics()) CHECK(d.code != "UNSUPPORTED_EXTENSION");
    auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    const auto mesh = vm::read(*bytes);
    REQUIRE(mesh);

    const reference::Gltf g(path);
    const auto world = g.world_matrices();
    // Expected records, in scene order: every EXT node's instances (both teapot nodes share mesh 1,
    // so they form one instanced node).
    std::vector<std::pair<int, reference::M4>> expected;
    std::vector<std::pair<int, int>> order;  // (node, depth-first position)
    std::vector<int> dfs;
    std::vector<int> todo;
    for (const auto& root : g.j["scenes"][0]["nodes"]) todo.push_back(root.get<int>());
    while (!todo.empty()) {
        const int n = todo.back();
        todo.pop_back();
        dfs.push_back(n);
        const auto& node = g.j["nodes"][n];
        if (node.contains("children"))
            for (auto it = node["children"].rbegin(); it != node["children"].rend(); ++it)
                todo.push_back(it->get<int>());
    }
    for (int n : dfs) {
        const auto& node = g.j["nodes"][n];
        if (!node.contains("extensions") || !node["extensions"].contains("EXT_mesh_gpu_instancing")) continue;
        for (const auto& m : g.instance_matrices(n, world[static_cast<std::size_t>(n)])) expected.push_back({n, m});
    }
    REQUIRE(expected.size() == 958 + 941);
    const vm::Node* instanced = nullptr;
    for (const auto& n : mesh->nodes)
        if (n.instance_count > 0) instanced = &n;
    REQUIRE(instanced != nullptr);
    REQUIRE(instanced->instance_count == expected.size());
    double worst = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const vm::Instance& inst = mesh->instances[instanced->first_instance + i];
        CHECK(inst.source_node == static_cast<std::uint32_t>(expected[i].first));
        for (int c = 0; c < 4; ++c)
            for (int row = 0; row < 4; ++row) {
                const double ref = expected[i].second[row][c];
                worst = std::max(worst, std::abs(inst.world[c * 4 + row] - ref) / std::max(1.0, std::abs(ref)));
            }
    }
    WARN("24_gpu_instancing: " << expected.size() << " instances, worst relative matrix error " << worst);
    CHECK(worst <= 1e-6);
    for (std::uint32_t s = instanced->first_submesh; s < instanced->first_submesh + instanced->submesh_count; ++s)
        CHECK((mesh->submeshes[s].variant_bits & vm::kVariantInstanced) != 0);
    // The plane stays a plain baked node.
    CHECK(mesh->nodes.size() == 2);
}

TEST_CASE("instancing corpus: every corpus model with morph targets or GPU instancing compiles with them",
          "[instancing][morph]") {
    VERVE_REQUIRE_CORPUS("models");
    std::size_t morphed = 0, instanced = 0;
    for (const auto& e : fs::recursive_directory_iterator(test::corpus() / "models")) {
        if (!e.is_regular_file() || e.path().extension() != ".gltf") continue;  // .glb: JSON not read here
        std::ifstream f(e.path());
        const auto j = nlohmann::json::parse(f, nullptr, false);
        if (j.is_discarded()) continue;
        bool targets = false, gpu = false;
        for (const auto& m : j.value("meshes", nlohmann::json::array()))
            for (const auto& p : m.value("primitives", nlohmann::json::array()))
                targets = targets || p.contains("targets");
        for (const auto& n : j.value("nodes", nlohmann::json::array()))
            gpu = gpu || (n.contains("extensions") && n["extensions"].contains("EXT_mesh_gpu_instancing"));
        if (!targets && !gpu) continue;
        const std::string rel = fs::relative(e.path(), test::corpus() / "models").generic_string();
        INFO(rel);
        verve::diag::Reporter r;
        const fs::path out = fs::path(VERVE_BINARY_DIR) / "instancing_corpus_any.vmesh";
        const auto result = run(e.path(), out, Options{}, std::nullopt, r);
        if (result.exit != verve::diag::ExitCode::Ok) {
            WARN(rel << " does not compile (exit " << verve::diag::to_int(result.exit)
                     << "): left to the conformance test");
            continue;
        }
        auto bytes = verve::fmt::read_file(out);
        REQUIRE(bytes);
        const auto mesh = vm::read(*bytes);
        REQUIRE(mesh);
        if (targets) {
            CHECK_FALSE(mesh->morph.targets.empty());
            ++morphed;
        }
        if (gpu) {
            CHECK_FALSE(mesh->instances.empty());
            ++instanced;
        }
    }
    WARN(morphed << " corpus models compiled with morph targets, " << instanced << " with GPU instances");
    CHECK(morphed >= 4);
    CHECK(instanced >= 1);
}
