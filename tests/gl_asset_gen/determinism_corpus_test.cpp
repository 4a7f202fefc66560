// Determinism on third-party models: two runs, and --jobs 1 against --jobs 2, give the same bytes
// (textures, a large mesh, morph targets, GPU instancing, meshopt compression).
#include <catch2/catch.hpp>

#include "buildsys_support.h"
#include "corpus.h"

namespace fs = std::filesystem;
namespace test = verve::gl_asset_gen::test;

TEST_CASE("determinism: corpus models compile to identical bytes across runs and --jobs", "[buildsys][corpus]") {
    VERVE_REQUIRE_CORPUS("models");
    const fs::path dir = test::fresh_dir("determinism_corpus");
    for (const char* model :
         {"khronos/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf", "khronos/ReciprocatingSaw/glTF/ReciprocatingSaw.gltf",
          "khronos/BoxTexturedNonPowerOfTwo/glTF-Binary/BoxTextured.glb",
          "khronos/AnimatedMorphSphere/glTF-Binary/AnimatedMorphSphere.glb",
          "blender/12_orm_two_uvmaps/12_orm_two_uvmaps.gltf", "blender/24_gpu_instancing/24_gpu_instancing.gltf",
          "compressed/BoxMeshopt.glb"}) {
        const fs::path in = test::corpus() / "models" / model;
        INFO(model);
        if (!fs::exists(in)) {
            WARN("SKIPPED: " << in.string() << " is absent");
            continue;
        }
        const std::string exe = test::quote(GL_ASSET_GEN_EXE) + " " + test::quote(in.string());
        REQUIRE(test::shell(exe + " -o a.vmesh --jobs 1", nullptr, dir) == 0);
        REQUIRE(test::shell(exe + " -o b.vmesh --jobs 2", nullptr, dir) == 0);
        REQUIRE(test::shell(exe + " -o c.vmesh --jobs 2", nullptr, dir) == 0);
        const auto a = test::read_bytes(dir / "a.vmesh");
        CHECK(!a.empty());
        CHECK(a == test::read_bytes(dir / "b.vmesh"));
        CHECK(a == test::read_bytes(dir / "c.vmesh"));
    }
}
