// The LTC rect light: on changes the lit pixels, off restores them exactly, single-sided.
#include <catch2/catch.hpp>

#include <cmath>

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

TEST_CASE("the rect light matches the analytic form factor on a diffuse floor within 2%", "[gl][ltc]") {
    // With the clamped-cosine tables (M = I, magnitude 1, Fresnel moment 0) the reflected radiance
    // under the centre of a rect of half sizes a, b at height h is L * FF * (albedo + F0), with the
    // form factor of a parallel rectangle (four corner-aligned quarters):
    //   FF = 4 / (2 pi) [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))],
    //   X = a/h, Y = b/h (Howell's catalogue, configuration B-3, a point parallel to a rectangle).
    Scene scene = test::scene_of(test::cube_on_floor(), 0.0f);
    scene.ltc = test::cosine_ltc();
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame();
    f.tonemap = false;
    f.background = false;
    const float L = 2.0f, a = 0.5f, b = 0.5f, h = 1.0f;
    auto l = parse_light("rect:1.5,1,1.5,0.5,0,0,0,0,0.5,2");
    REQUIRE(l.ok());
    f.lights = {*l};
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    const double X = a / h, Y = b / h;
    const double ff = 4.0 / (2.0 * 3.14159265358979) *
                      (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
                       Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y)));
    const double albedo = 0.8;  // the floor's base colour, dielectric (F0 = 0.04)
    const double expected = L * ff * (albedo + 0.04);
    const auto [x, y] = test::project(f, {1.5f, 0, 1.5f});
    const double got = srgb_to_linear(img->pixel(x, y)[0]);
    INFO("form factor " << ff << ": expected " << expected << ", rendered " << got);
    CHECK(std::abs(got - expected) / expected < 0.02);
}
