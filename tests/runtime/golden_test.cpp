// Golden images of the test scenes, compared by PSNR. Regenerate on purpose with
//   VERVE_REGENERATE_GOLDENS=1 ctest -R runtime_golden   (writes tests/runtime/golden/*.png)
// and review the pictures before committing them.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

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
    if (const char* regen = std::getenv("VERVE_REGENERATE_GOLDENS"); regen && std::string(regen) == "1") {
        std::filesystem::create_directories(kGoldenDir);
        REQUIRE(write_png(path, *img).ok());
        WARN("regenerated " << path.string());
        return;
    }
    auto golden = read_png(path);
    if (!golden.ok())
        FAIL("no golden " << path.string() << ": run with VERVE_REGENERATE_GOLDENS=1 to create it");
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
    check_golden("mixed_materials", test::scene_of(test::mixed_materials()),
                 frame(20, -25, 4.5f, {0, 0.6f, 0}));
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
