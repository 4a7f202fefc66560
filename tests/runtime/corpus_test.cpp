// Previews of corpus models: ../shared/corpus glTF compiled by this build's gl_asset_gen, rendered
// by vpreview without GL errors. Skipped with a message when the corpus is absent; a tool that
// fails fails the test.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "compiled_samples.h"
#include "process.h"
#include "scratch_dir.h"
#include "verve/runtime/draw_stream.h"
#include "verve/runtime/image.h"
#include "verve/runtime/renderer.h"

namespace fs = std::filesystem;

namespace {

void preview(const std::string& name) {
    const fs::path model = verve::runtime::test::corpus_model(name);
    if (model.empty()) {
        WARN("skipped: " << name << " is not in " << VERVE_CORPUS_DIR);
        return;
    }
    const fs::path tool = verve::runtime::test::gl_asset_gen_tool();
    const fs::path dir = verve::test_support::scratch_dir("runtime_corpus");
    const fs::path vmesh = dir / (name + ".vmesh"), png = dir / (name + ".png");
    using verve::test_support::quote;
    std::string log;
    const std::string compile =
        verve::test_support::command(tool, quote(model.string()) + " -o " + quote(vmesh.string()));
    if (verve::test_support::shell(compile, &log) != 0 || !fs::exists(vmesh))
        FAIL("gl_asset_gen could not compile " << model.string() << ":\n" << log);
    const std::string render =
        verve::test_support::command(VPREVIEW_EXE, quote(vmesh.string()) + " --size 128x128 -o " + quote(png.string()));
    const int rc = verve::test_support::shell(render, &log);
    INFO("vpreview: " << log);
    REQUIRE(rc == 0);
    auto img = verve::runtime::read_png(png);
    REQUIRE(img.ok());
    CHECK(img->width == 128);
    // Something was drawn over the background.
    std::size_t distinct = 0;
    for (std::size_t i = 4; i < img->rgba.size(); i += 4)
        if (img->rgba[i] != img->rgba[0] || img->rgba[i + 1] != img->rgba[1] || img->rgba[i + 2] != img->rgba[2])
            ++distinct;
    CHECK(distinct > 500);
}

}  // namespace

TEST_CASE("corpus preview: ReciprocatingSaw", "[corpus]") {
    preview("ReciprocatingSaw");
}
TEST_CASE("corpus preview: DamagedHelmet", "[corpus]") {
    preview("DamagedHelmet");
}

namespace {

using verve::runtime::test::compile_sample;

verve::runtime::Stream sample_stream(const verve::vmesh::Mesh& mesh) {
    using namespace verve::runtime;
    StreamInput in;
    in.mesh = &mesh;
    const Camera cam = auto_camera(scene_bounds(mesh), 1.0f);
    in.view_projection = multiply(projection_matrix(cam, 1.0f), view_matrix(cam));
    in.lights = default_lights();
    return build_stream(in);
}

// gl_asset_gen's output for sample-inputs/NAME, loaded (compile_sample fails the test otherwise).
std::optional<verve::vmesh::Mesh> compiled_mesh(const std::string& name) {
    const fs::path path = compile_sample(name);
    auto mesh = verve::runtime::load_mesh(path);
    REQUIRE(mesh.ok());
    return std::move(*mesh);
}

// compiled_mesh(NAME) under a constant environment of radiance 0.5.
std::optional<verve::runtime::Scene> sample_scene(const std::string& name) {
    auto mesh = compiled_mesh(name);
    if (!mesh) return std::nullopt;
    verve::runtime::Scene scene;
    scene.mesh = std::move(*mesh);
    scene.environment = verve::runtime::constant_environment(0.5f);
    return scene;
}

// A 64 x 64 frame framed on the whole scene.
verve::runtime::FrameOptions small_frame(const verve::runtime::Scene& scene) {
    verve::runtime::FrameOptions f;
    f.width = f.height = 64;
    f.camera = verve::runtime::auto_camera(verve::runtime::scene_bounds(scene.mesh), 1.0f);
    return f;
}

}  // namespace

TEST_CASE("sample mixed_materials: two SET_PIPELINE, the base-only submesh without maps", "[samples]") {
    using namespace verve::runtime;
    const auto mesh = compiled_mesh("mixed_materials");
    if (!mesh) return;
    const Stream s = sample_stream(*mesh);
    INFO(dump(s, *mesh));
    CHECK(count(s, Op::SetPipeline) == 2);
    CHECK(std::find(s.programs.begin(), s.programs.end(), verve::vmesh::kVariantPbr) != s.programs.end());
}

TEST_CASE("sample instanced_grid: gl_asset_gen's output is one instanced draw of 256 instances", "[samples]") {
    using namespace verve::runtime;
    const auto mesh = compiled_mesh("instanced_grid");
    if (!mesh) return;
    const Stream s = sample_stream(*mesh);
    INFO(dump(s, *mesh));
    REQUIRE(mesh->instances.size() == 256);
    CHECK(count(s, Op::DrawPbr) == 0);
    REQUIRE(count(s, Op::DrawPbrInstanced) == 1);
    for (const Command& c : s.commands)
        if (c.op == Op::DrawPbrInstanced) CHECK(c.instance_count == 256);
    CHECK(std::find(s.programs.begin(), s.programs.end(),
                    verve::vmesh::kVariantPbr | verve::vmesh::kVariantInstanced) != s.programs.end());
}

TEST_CASE("sample morph_cube: previews at weights (0) and (1) differ where the target moves", "[samples]") {
    using namespace verve::runtime;
    const auto scene = sample_scene("morph_cube");
    if (!scene) return;
    REQUIRE(scene->mesh.morph.targets.size() == 1);
    CHECK(scene->mesh.morph.targets[0].name == "bulge");
    auto r = Renderer::create(*scene);
    REQUIRE(r.ok());
    // Framed on the box of every weight in [0, 1]: the bulge (+0.5 in y on the top) stays in view.
    FrameOptions f = small_frame(*scene);
    f.morph_weights = {0.0f};
    auto flat = (*r)->render(f);
    REQUIRE(flat.ok());
    f.morph_weights = {1.0f};
    auto moved = (*r)->render(f);
    REQUIRE(moved.ok());
    // The target lifts the top face: pixels differ, and only in the upper part of the picture.
    std::size_t upper = 0, lower = 0;
    for (std::size_t y = 0; y < 64; ++y)
        for (std::size_t x = 0; x < 64; ++x) {
            const std::size_t i = (y * 64 + x) * 4;
            bool differs = false;
            for (int c = 0; c < 3; ++c) differs = differs || flat->rgba[i + c] != moved->rgba[i + c];
            if (differs) (y < 40 ? upper : lower) += 1;
        }
    INFO("differing pixels: " << upper << " above row 40, " << lower << " below");
    CHECK(upper > 50);
    CHECK(upper > 4 * lower);
}

TEST_CASE("every sample scene renders without GL errors, morph weights 0 and 1 differ", "[samples]") {
    using namespace verve::runtime;
    for (const char* name : {"mixed_materials", "shadow", "instanced_grid", "morph_cube", "area_light", "hierarchy"}) {
        const auto scene = sample_scene(name);
        if (!scene) continue;
        auto r = Renderer::create(*scene);
        REQUIRE(r.ok());
        FrameOptions f = small_frame(*scene);
        f.morph_weights.assign(scene->mesh.morph.targets.size(), 0.0f);
        auto img = (*r)->render(f);
        INFO(name << ": " << (img.ok() ? std::string("ok") : img.error().code + " " + img.error().message));
        REQUIRE(img.ok());
        if (!scene->mesh.morph.targets.empty()) {
            f.morph_weights.assign(scene->mesh.morph.targets.size(), 1.0f);
            auto moved = (*r)->render(f);
            REQUIRE(moved.ok());
            CHECK(differing_pixels(*img, *moved) > 20);
        }
    }
}
