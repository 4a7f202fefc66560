// Our own sample scenes (sample-inputs/, written by scripts/make-sample-inputs) compile, and the
// seed's mixed-materials pair yields the two variants it exists to show.
#include <catch2/catch.hpp>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace fs = std::filesystem;
namespace vm = verve::vmesh;

namespace {

vm::Mesh compile_sample(const std::string& name, const Options& options = Options{}) {
    const fs::path in = fs::path(VERVE_SOURCE_DIR) / "sample-inputs" / name;
    const fs::path out = fs::path(VERVE_BINARY_DIR) / ("sample_" + fs::path(name).stem().string() +
                                                       (options.flatten_instances ? "_flat" : "") + ".vmesh");
    verve::diag::Reporter r;
    const auto result = run(in, out, options, std::nullopt, r);
    INFO(name);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    const auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    auto mesh = vm::read(*bytes);
    REQUIRE(mesh);
    return std::move(*mesh);
}

}  // namespace

TEST_CASE("mixed materials: pbr|normal_map|emissive beside pbr", "[samples]") {
    const auto mesh = compile_sample("mixed_materials.gltf");
    REQUIRE(mesh.submeshes.size() == 2);
    CHECK(vm::variant_names(mesh.submeshes[0].variant_bits) ==
          std::vector<std::string>{"pbr", "normal_map", "emissive"});
    CHECK(vm::variant_names(mesh.submeshes[1].variant_bits) == std::vector<std::string>{"pbr"});
    // The base-only cube stores no tangents; both sample the same base-colour texture (stored once).
    CHECK(mesh.submeshes[1].attributes[static_cast<std::size_t>(vm::Attribute::Tangent)].empty());
    CHECK(mesh.submeshes[0].textures[0] == mesh.submeshes[1].textures[0]);
    CHECK(mesh.textures.size() == 4);
    CHECK(mesh.textures[static_cast<std::size_t>(mesh.submeshes[0].textures[0])].srgb);
    CHECK(mesh.textures[static_cast<std::size_t>(mesh.submeshes[0].textures[3])].srgb);
    CHECK_FALSE(mesh.textures[static_cast<std::size_t>(mesh.submeshes[0].textures[2])].srgb);
    CHECK(mesh.nodes[0].name == "FullPBRCube");
}

TEST_CASE("every sample scene compiles", "[samples]") {
    for (const char* name :
         {"shadow.gltf", "morph_cube.gltf", "instanced_grid.gltf", "area_light.gltf", "hierarchy.glb"}) {
        const auto mesh = compile_sample(name);
        CHECK_FALSE(mesh.submeshes.empty());
    }
    const auto grid = compile_sample("instanced_grid.gltf");
    CHECK(grid.nodes.size() == 1);  // one node of 256 instances (instancing_test.cpp checks them)
    CHECK(grid.instances.size() == 256);
}

TEST_CASE("hierarchy sample: mirrored nodes keep front faces and flip the handedness", "[samples]") {
    // The four nodes share one mesh: baked copies (--flatten-instances) in their own nodes
    // (--keep-nodes) are what this test is about.
    Options flat;
    flat.flatten_instances = true;
    flat.keep_nodes = true;
    const auto mesh = compile_sample("hierarchy.glb", flat);
    REQUIRE(mesh.nodes.size() == 4);
    for (const auto& s : mesh.submeshes) {
        const std::string& name = mesh.nodes[s.node].name;
        const auto& p = s.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
        const auto& n = s.attributes[static_cast<std::size_t>(vm::Attribute::Normal)];
        const auto& t = s.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)];
        REQUIRE(t.size() == 4 * s.vertex_count);
        for (std::size_t k = 0; k < s.indices.size(); k += 3) {
            const float* a = &p[s.indices[k] * 3];
            const float* b = &p[s.indices[k + 1] * 3];
            const float* c = &p[s.indices[k + 2] * 3];
            const double e1[3] = {double{b[0]} - a[0], double{b[1]} - a[1], double{b[2]} - a[2]};
            const double e2[3] = {double{c[0]} - a[0], double{c[1]} - a[1], double{c[2]} - a[2]};
            const double g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                 e1[0] * e2[1] - e1[1] * e2[0]};
            const float* na = &n[s.indices[k] * 3];
            INFO(name << " triangle " << k / 3);
            CHECK(g[0] * na[0] + g[1] * na[1] + g[2] * na[2] > 0);  // outward winding after baking
        }
        const bool mirrored = name == "Mirrored" || name == "MirroredChild";
        // The cube's UVs are not mirrored, so handedness is +1 except under a mirroring transform.
        for (std::size_t v = 0; v < s.vertex_count; ++v) CHECK(t[v * 4 + 3] == (mirrored ? -1.0f : 1.0f));
    }
}
