// Previews of models compiled with float32 geometry (--geometry raw) and with the compact default
// (quantized, meshopt-coded) agree to a PSNR of at least kMinPsnr dB: the runtime's decode of the normalized
// integer attributes (vmesh 1.1, "Compact geometry") draws the same picture. The bound is
// documented in docs/formats/vmesh.md; scripts/bench/mesh covers the rest of the corpus.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "compiled_samples.h"
#include "process.h"
#include "scratch_dir.h"
#include "verve/runtime/camera.h"
#include "verve/runtime/renderer.h"
#include "verve/runtime/scene.h"

namespace fs = std::filesystem;

namespace {

// Measured (96 x 96, weights 0.5; 2026-12-23, with the coded morph atlas against the raw RGBA16F
// one): mixed_materials 80.2 dB, instanced_grid 85.6, morph_cube 83.0, MorphPrimitivesTest 45.5,
// ReciprocatingSaw 66.8, AnimatedMorphSphere 68.6, MorphStressTest 53.9, AnimatedMorphCube 57.2;
// an attribute decode error (a wrong scale, a swapped octahedral axis) gives below 20 dB.
constexpr double kMinPsnr = 40.0;

// sample-inputs/NAME or ../shared/corpus/models/*/NAME/glTF/NAME.gltf; empty when absent.
fs::path source_of(const std::string& name) {
    fs::path sample = fs::path(VERVE_SOURCE_DIR) / "sample-inputs" / (name + ".gltf");
    return fs::exists(sample) ? sample : verve::runtime::test::corpus_model(name);
}

fs::path compile(const fs::path& tool, const fs::path& source, const std::string& level) {
    const fs::path dir = verve::test_support::scratch_dir("runtime_compact");
    const fs::path out = dir / (source.stem().string() + "." + level + "." + std::to_string(getpid()) + ".vmesh");
    using verve::test_support::quote;
    std::string log;
    const int rc =
        verve::test_support::shell(verve::test_support::command(tool, quote(source.string()) + " -o " +
                                                                          quote(out.string()) + " --geometry " + level),
                                   &log);
    INFO("gl_asset_gen: " << log);
    REQUIRE(rc == 0);
    return out;
}

verve::runtime::Image render(const fs::path& file, const verve::runtime::Camera& camera) {
    using namespace verve::runtime;
    auto mesh = load_mesh(file);
    REQUIRE(mesh.ok());
    Scene scene;
    scene.mesh = std::move(*mesh);
    scene.environment = constant_environment(0.5f);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f;
    f.width = f.height = 96;
    f.camera = camera;
    f.morph_weights.assign(scene.mesh.morph.targets.size(), 0.5f);
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    return std::move(*img);
}

}  // namespace

TEST_CASE("compact geometry: previews match the float32 ones within the documented PSNR", "[corpus][compact]") {
    const fs::path tool = verve::runtime::test::gl_asset_gen_tool();  // fails the test when it is not built
    // The morph models also compare the raw atlas (RGBA16F) with the coded one (int16-meshopt).
    for (const char* name : {"mixed_materials", "morph_cube", "instanced_grid", "hierarchy", "ReciprocatingSaw",
                             "MorphPrimitivesTest", "AnimatedMorphSphere", "MorphStressTest", "AnimatedMorphCube"}) {
        const fs::path source = source_of(name);
        if (source.empty()) {
            WARN("skipped: " << name << " is in neither sample-inputs nor " << VERVE_CORPUS_DIR);
            continue;
        }
        const fs::path raw = compile(tool, source, "raw"), compact = compile(tool, source, "compressed");
        auto raw_mesh = verve::runtime::load_mesh(raw);
        REQUIRE(raw_mesh.ok());
        // One camera for both: framed on the float32 model's bounds.
        const auto camera = verve::runtime::auto_camera(verve::runtime::scene_bounds(*raw_mesh), 1.0f);
        const double db = verve::runtime::psnr(render(raw, camera), render(compact, camera));
        INFO(name << ": " << db << " dB");
        WARN(name << ": raw against compact previews " << db << " dB");
        CHECK(db >= kMinPsnr);
        fs::remove(raw);
        fs::remove(compact);
    }
}
