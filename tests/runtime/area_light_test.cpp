// The LTC rect light: on changes the lit pixels, off restores them exactly, single-sided.
#include <catch2/catch.hpp>

#include "render_support.h"
#include "test_scenes.h"

using namespace verve;
using namespace verve::runtime;

namespace {

FrameOptions frame() {
    FrameOptions f;
    f.width = f.height = 96;
    f.camera.yaw_deg = 20;
    f.camera.pitch_deg = -40;
    f.camera.distance = 6;
    f.camera.target = {0, 0.5f, 0};
    f.lights = {};
    return f;
}

Light rect(float ny) {
    auto l = parse_light(ny < 0 ? "rect:1.5,1.5,1.5,0.5,0,0,0,0,0.5,6" : "rect:1.5,1.5,1.5,0,0,0.5,0.5,0,0,6");
    REQUIRE(l.ok());
    return *l;
}

}  // namespace

TEST_CASE("area light on changes the lit pixels, off restores them exactly", "[gl][ltc]") {
    Scene scene = test::scene_of(test::cube_on_floor());
    scene.ltc = test::cosine_ltc();
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame();
    auto before = (*r)->render(f);
    f.lights = {rect(-1)};  // facing down, above the floor at (1.5, 1.5, 1.5)
    auto on = (*r)->render(f);
    f.lights = {};
    auto after = (*r)->render(f);
    REQUIRE(before.ok());
    REQUIRE(on.ok());
    REQUIRE(after.ok());
    CHECK(before->rgba == after->rgba);
    CHECK(differing_pixels(*before, *on) > 300);
    // The floor right under the light brightens.
    const auto [x, y] = test::project(f, {1.5f, 0, 1.5f});
    CHECK(test::luminance(*on, x, y) > 1.5f * test::luminance(*before, x, y));
}

TEST_CASE("the rect light is single-sided: facing up it does not light the floor", "[gl][ltc]") {
    Scene scene = test::scene_of(test::cube_on_floor());
    scene.ltc = test::cosine_ltc();
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame();
    auto off = (*r)->render(f);
    f.lights = {rect(1)};  // cross(ex, ey) = +y
    auto up = (*r)->render(f);
    REQUIRE(off.ok());
    REQUIRE(up.ok());
    const auto [x, y] = test::project(f, {1.5f, 0, 1.5f});
    for (int c = 0; c < 3; ++c) CHECK(std::abs(int(off->pixel(x, y)[c]) - int(up->pixel(x, y)[c])) <= 1);
}
