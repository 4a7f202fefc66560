// Golden images of the test scenes (in-code copies, runtime only) and of gl_asset_gen's compiled
// sample-inputs (compiled_*.png: the whole chain, skipped when gl_asset_gen is not built),
// compared by PSNR. Regenerate on purpose with
//   VERVE_REGENERATE_GOLDENS=1 ctest -R runtime_golden   (writes tests/runtime/golden/*.png)
// and review the pictures before committing them.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "compiled_samples.h"
#include "regenerate_goldens.h"
#include "render_support.h"
#include "test_scenes.h"

using namespace verve;
using namespace verve::runtime;

namespace {

constexpr double kMinPsnr = 35.0;  // dB over RGB; llvmpipe versions differ by a few codes at edges

const std::filesystem::path kGoldenDir = std::filesystem::path(VERVE_SOURCE_DIR) / "tests/runtime/golden";

void check_golden(const std::string& name, Scene scene, const FrameOptions& f) {
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    auto img = (*r)->render(f);
    if (!img.ok()) FAIL(img.error().code << ": " << img.error().message);
    auto again = (*r)->render(f);
    REQUIRE(again.ok());
    CHECK(img->rgba == again->rgba);  // stable across runs
    const auto path = kGoldenDir / (name + ".png");
    if (verve::test_support::regenerate_goldens()) {
        std::filesystem::create_directories(kGoldenDir);
        REQUIRE(write_png(path, *img).ok());
        WARN("regenerated " << path.string());
        return;
    }
    auto golden = read_png(path);
    if (!golden.ok()) FAIL("no golden " << path.string() << ": run with VERVE_REGENERATE_GOLDENS=1 to create it");
    const double p = psnr(*img, *golden);
    INFO(name << ": PSNR " << p << " dB against " << path.string());
    if (p < kMinPsnr) {
        const auto out = std::filesystem::path(VERVE_BINARY_DIR) / ("golden_" + name + "_actual.png");
        (void)write_png(out, *img);
        INFO("actual image written to " << out.string());
    }
    CHECK(p >= kMinPsnr);
}

FrameOptions frame(float yaw, float pitch, float distance, Vec3 target) {
    return test::frame_at(yaw, pitch, distance, target, 96);
}

}  // namespace

TEST_CASE("golden: mixed materials", "[golden]") {
    check_golden("mixed_materials", test::scene_of(test::mixed_materials()), frame(20, -25, 4.5f, {0, 0.6f, 0}));
}

TEST_CASE("golden: cube on floor with its shadow", "[golden]") {
    check_golden("cube_on_floor", test::scene_of(test::cube_on_floor()), frame(30, -35, 6, {0, 0.5f, 0}));
}

TEST_CASE("golden: 16x16 instanced grid", "[golden]") {
    check_golden("instanced_grid", test::scene_of(test::instanced_grid()), frame(30, -40, 24, {0, 0, 0}));
}

TEST_CASE("golden: morph cube at weight 1", "[golden]") {
    FrameOptions f = frame(30, -20, 4, {0, 0.7f, 0});
    f.morph_weights = {1};
    check_golden("morph_cube", test::scene_of(test::morph_cube()), f);
}

TEST_CASE("golden: rect area light", "[golden]") {
    Scene s = test::scene_of(test::cube_on_floor());
    s.ltc = test::cosine_ltc();
    FrameOptions f = frame(20, -40, 6, {0, 0.5f, 0});
    auto l = parse_light("rect:1.5,1.5,1.5,0.5,0,0,0,0,0.5,6");
    REQUIRE(l.ok());
    f.lights = {*l};
    check_golden("area_light", std::move(s), f);
}

// Issue 16: shadows of every light kind, cascades, fog, the close-camera clip planes.
namespace {

Light light(const char* text) {
    auto l = parse_light(text);
    REQUIRE(l.ok());
    return *l;
}

}  // namespace

TEST_CASE("golden: point light shadow on the floor and the wall", "[golden][shadow]") {
    FrameOptions f = frame(0, -25, 8, {0, 1, -1.5f});
    f.lights = {light("point:2.5,2.2,1.5,14,shadow")};
    check_golden("point_shadow", test::scene_of(test::cube_floor_wall(), 0.1f), f);
}

TEST_CASE("golden: two shadowed lights (spot and point)", "[golden][shadow]") {
    FrameOptions f = frame(0, -40, 7, {0, 0.3f, 0});
    f.lights = {light("spot:-2.5,3,0,2.5,-3,0,10,30,45,shadow"), light("point:2.5,3,0.3,10,shadow")};
    check_golden("two_shadows", test::scene_of(test::cube_on_floor(), 0.1f), f);
}

TEST_CASE("golden: cascaded directional shadows down a long scene", "[golden][shadow][csm]") {
    const Scene scene = test::scene_of(test::long_scene());
    FrameOptions f = frame(0, -15, 6, {0, 0.5f, -6});
    f.camera = fit_clip_planes(f.camera, scene.mesh, 1.0f);
    f.lights = {light("dir:0.5,-1,-0.3,2.5,shadow")};
    check_golden("cascades_long", scene, f);
}

TEST_CASE("golden: rect area light casting", "[golden][shadow][area]") {
    Scene s = test::scene_of(test::cube_on_floor(), 0.1f);
    s.ltc = test::cosine_ltc();
    FrameOptions f = frame(0, -40, 7, {0, 0.3f, 0});
    f.lights = {light("rect:-1.5,2.5,0,0.3,0,0,0,0,0.3,30,shadow")};
    check_golden("area_light_shadow", std::move(s), f);
}

TEST_CASE("golden: fog, linear, exp and exp2", "[golden][fog]") {
    const char* modes[][2] = {{"fog_linear", "linear,0.5,0.5,0.5,3,12,0"},
                              {"fog_exp", "exp,0.5,0.5,0.5,0,0,0.15"},
                              {"fog_exp2", "exp2,0.5,0.5,0.5,0,0,0.15"}};
    for (const auto& [name, text] : modes) {
        FrameOptions f = frame(30, -20, 9, {0, 0.5f, 0});
        auto fog = parse_fog(text);
        REQUIRE(fog.ok());
        f.fog = *fog;
        check_golden(name, test::scene_of(test::cube_on_floor()), f);
    }
}

TEST_CASE("golden: explicit camera close to a small cube in a huge scene", "[golden][camera]") {
    const Scene scene = test::scene_of(test::far_cubes());
    FrameOptions f = frame(30, -20, 3, scene_bounds(scene.mesh).center());
    f.camera = fit_clip_planes(f.camera, scene.mesh, 1.0f);
    check_golden("close_camera", scene, f);
}

namespace {

// gl_asset_gen's output for sample-inputs/<name>, framed by the auto camera, 96x96.
void check_compiled(const std::string& name, const std::vector<float>& morph = {}, bool area_light = false) {
    const auto path = test::compile_sample(name);
    auto mesh = load_mesh(path);
    REQUIRE(mesh.ok());
    Scene scene = test::scene_of(std::move(*mesh));
    FrameOptions f;
    f.width = f.height = 96;
    f.shadow_map_size = 512;
    f.camera = auto_camera(scene_bounds(scene.mesh), 1.0f);
    f.morph_weights = morph;
    if (area_light) {
        scene.ltc = test::cosine_ltc();
        // The lights scripts/demo gives the scene (.vmesh stores none).
        auto rect = parse_light("rect:0,1.2,1.5,0,0.3,0,1,0,0,8");
        auto key = parse_light("dir:0.4,-1,-0.5,1.5");
        REQUIRE(rect.ok());
        REQUIRE(key.ok());
        f.lights = {*rect, *key};
    }
    check_golden("compiled_" + name, std::move(scene), f);
    std::filesystem::remove(path);
}

}  // namespace

TEST_CASE("golden: compiled mixed_materials", "[golden][compiled]") {
    check_compiled("mixed_materials");
}
TEST_CASE("golden: compiled shadow", "[golden][compiled]") {
    check_compiled("shadow");
}
TEST_CASE("golden: compiled instanced_grid (256 instances)", "[golden][compiled]") {
    check_compiled("instanced_grid");
}
TEST_CASE("golden: compiled morph_cube at weight 1", "[golden][compiled]") {
    check_compiled("morph_cube", {1.0f});
}
TEST_CASE("golden: compiled hierarchy", "[golden][compiled]") {
    check_compiled("hierarchy");
}
TEST_CASE("golden: compiled area_light with its rect light", "[golden][compiled]") {
    check_compiled("area_light", {}, true);
}
