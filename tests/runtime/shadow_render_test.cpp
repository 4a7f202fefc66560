// Shadows, fog, clip planes and the prepass on Mesa's surfaceless EGL, against geometry: each
// shadow test finds the floor or wall point hidden from the light by the caster (a ray from the
// light through the caster) and compares it with the same frame without that shadow. 128x128.
#include <catch2/catch.hpp>

#include <cmath>

#include "render_support.h"
#include "test_scenes.h"

using namespace verve;
using namespace verve::runtime;
using test::project;

namespace {

Light light(const char* text) {
    auto l = parse_light(text);
    REQUIRE(l.ok());
    return *l;
}

// Where the ray from `from` through `through` meets the plane `axis` = value (0 x, 1 y, 2 z).
Vec3 hit_plane(Vec3 from, Vec3 through, int axis, float value) {
    const Vec3 d = through - from;
    const float f[3] = {from.x, from.y, from.z}, dd[3] = {d.x, d.y, d.z};
    const float t = (value - f[axis]) / dd[axis];
    return from + d * t;
}

// A light of intensity 0 marked `,shadow`: the others then cast only when marked themselves.
Light no_default_casters() {
    return light("dir:0,-1,0,0,shadow");
}

Image render(const Scene& scene, const FrameOptions& f) {
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    auto img = (*r)->render(f);
    if (!img.ok()) FAIL(img.error().code << ": " << img.error().message);
    return *img;
}

// The pixel of world point p, which must be in the frame.
std::pair<std::uint32_t, std::uint32_t> pixel_of(const FrameOptions& f, Vec3 p) {
    const auto xy = project(f, p);
    INFO("(" << p.x << ", " << p.y << ", " << p.z << ") at pixel " << xy.first << ", " << xy.second);
    REQUIRE(xy.first < f.width);
    REQUIRE(xy.second < f.height);
    return xy;
}

float lum_at(const Image& img, const FrameOptions& f, Vec3 p) {
    const auto [x, y] = pixel_of(f, p);
    return test::luminance(img, x, y);
}

}  // namespace

TEST_CASE("a shadowed point light shadows the floor and the wall", "[gl][shadow][point]") {
    const Scene scene = test::scene_of(test::cube_floor_wall(), 0.02f);
    FrameOptions f = test::frame_at(0, -25, 8, {0, 1, -1.5f}, 128);
    const Vec3 lp{2.5f, 2.2f, 1.5f};
    f.lights = {light("point:2.5,2.2,1.5,14,shadow")};
    const Image shadowed = render(scene, f);
    f.lights = {light("point:2.5,2.2,1.5,14")};
    const Image plain = render(scene, f);
    // Rays through the cube's inside: to the floor (y = 0) and to the wall (z = -3).
    const Vec3 on_floor = hit_plane(lp, {0, 0.7f, -1}, 1, 0);
    const Vec3 on_wall = hit_plane(lp, {0, 1.5f, -1}, 2, -3);
    REQUIRE(on_floor.x > -3);
    REQUIRE(on_wall.y > 0.2f);
    for (const Vec3 p : {on_floor, on_wall}) {
        const float a = lum_at(shadowed, f, p), b = lum_at(plain, f, p);
        INFO("at (" << p.x << ", " << p.y << ", " << p.z << "): shadowed " << a << " plain " << b);
        CHECK(a < 0.3f * b);
    }
    // Lit places stay lit (no acne): the floor in front, the wall beside the shadow.
    for (const Vec3 p : {Vec3{1.5f, 0, 1.0f}, Vec3{1.5f, 1.5f, -3}}) {
        const float a = lum_at(shadowed, f, p), b = lum_at(plain, f, p);
        INFO("at (" << p.x << ", " << p.y << ", " << p.z << "): shadowed " << a << " plain " << b);
        CHECK(a == Approx(b).epsilon(0.03));
    }
}

TEST_CASE("two shadowed lights: each casts its own shadow, composited", "[gl][shadow]") {
    const Scene scene = test::scene_of(test::cube_on_floor(), 0.02f);
    FrameOptions f = test::frame_at(0, -40, 7, {0, 0.3f, 0}, 128);
    const Vec3 sp{-2.5f, 3, 0}, pp{2.5f, 3, 0.3f};
    f.lights = {light("spot:-2.5,3,0,2.5,-3,0,10,30,45,shadow"), light("point:2.5,3,0.3,10,shadow")};
    const Image both = render(scene, f);
    f.lights = {no_default_casters(), light("spot:-2.5,3,0,2.5,-3,0,10,30,45"), light("point:2.5,3,0.3,10")};
    const Image none = render(scene, f);
    // The spot's shadow falls on +x, the point light's on -x; each keeps the other light's share.
    const Vec3 spot_shadow = hit_plane(sp, {0.2f, 0.4f, 0}, 1, 0);
    const Vec3 point_shadow = hit_plane(pp, {-0.2f, 0.4f, 0.3f}, 1, 0);
    REQUIRE(spot_shadow.x > 0.5f);
    REQUIRE(point_shadow.x < -0.5f);
    for (const Vec3 p : {spot_shadow, point_shadow}) {
        const float a = lum_at(both, f, p), b = lum_at(none, f, p);
        INFO("at (" << p.x << ", " << p.y << ", " << p.z << "): shadowed " << a << " unshadowed " << b);
        CHECK(a < 0.8f * b);
        CHECK(a > 0.05f * b);  // the other light still reaches it
    }
}

TEST_CASE("a rect light that casts shadows the floor behind the cube", "[gl][shadow][area]") {
    Scene scene = test::scene_of(test::cube_on_floor(), 0.02f);
    scene.ltc = test::cosine_ltc();
    FrameOptions f = test::frame_at(0, -40, 7, {0, 0.3f, 0}, 128);
    f.lights = {light("rect:-1.5,2.5,0,0.3,0,0,0,0,0.3,30,shadow")};
    const Image shadowed = render(scene, f);
    f.lights = {light("rect:-1.5,2.5,0,0.3,0,0,0,0,0.3,30")};
    const Image plain = render(scene, f);
    const Vec3 behind = hit_plane({-1.5f, 2.5f, 0}, {0.45f, 0.5f, 0}, 1, 0);  // through the cube
    REQUIRE(behind.x > 0.6f);
    const float a = lum_at(shadowed, f, behind), b = lum_at(plain, f, behind);
    INFO("behind the cube: shadowed " << a << " plain " << b);
    CHECK(a < 0.3f * b);
    const float la = lum_at(shadowed, f, {-2, 0, 1.5f}), lb = lum_at(plain, f, {-2, 0, 1.5f});
    CHECK(la == Approx(lb).epsilon(0.03));
}

TEST_CASE("fog blends towards its colour by the seed's formulas of the radial distance", "[gl][fog]") {
    const Scene scene = test::scene_of(test::cube_on_floor());
    FrameOptions f = test::frame_at(0, -20, 7, {0, 0.3f, 0}, 128);
    f.lights = {};
    f.tonemap = false;  // linear radiance out: the blend is measurable
    const Image clear = render(scene, f);
    const Vec3 eye = eye_position(f.camera);
    for (const char* text : {"linear,1,0.1,0.1,4,12,0", "exp,1,0.1,0.1,0,0,0.12", "exp2,1,0.1,0.1,0,0,0.12"}) {
        auto fog = parse_fog(text);
        REQUIRE(fog.ok());
        f.fog = *fog;
        const Image fogged = render(scene, f);
        for (const Vec3 p : {Vec3{-1.5f, 0, 2.0f}, Vec3{1.0f, 0, -2.5f}, Vec3{0, 1.0f, 0.2f}}) {
            const auto [x, y] = pixel_of(f, p);
            const float c0 = srgb_to_linear(clear.pixel(x, y)[0]), c = srgb_to_linear(fogged.pixel(x, y)[0]);
            const float measured = (c - c0) / (1.0f - c0);
            const float expected = fog_fraction(*fog, length(p - eye));
            INFO(text << " at distance " << length(p - eye) << ": measured " << measured << " expected " << expected);
            CHECK(measured == Approx(expected).margin(0.03));
        }
        // The background is not fogged.
        CHECK(std::equal(clear.pixel(0, 0), clear.pixel(0, 0) + 4, fogged.pixel(0, 0)));
    }
}

TEST_CASE("an explicit camera close to a small cube in a huge scene draws the cube", "[gl][camera]") {
    const Scene scene = test::scene_of(test::far_cubes());
    FrameOptions f = test::frame_at(30, -20, 3, scene_bounds(scene.mesh).center(), 64);
    f.camera = fit_clip_planes(f.camera, scene.mesh, 1.0f);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    CHECK((*r)->last_stats().draws >= 1);
    auto picked = (*r)->pick(f, 32, 32);
    REQUIRE(picked.ok());
    CHECK(*picked == 0);  // "Small"
}

TEST_CASE("the debug views show the prepass: world normals and linear depth", "[gl][prepass]") {
    const Scene scene = test::scene_of(test::cube_on_floor());
    FrameOptions f = test::frame_at(0, -35, 6, {0, 0.5f, 0}, 96);
    f.debug = DebugView::Normals;
    const Image normals = render(scene, f);
    const auto [tx, ty] = pixel_of(f, {0, 1, 0});  // the cube's top: normal +y
    const std::uint8_t* top = normals.pixel(tx, ty);
    CHECK(std::abs(top[0] - 128) <= 2);
    CHECK(top[1] >= 253);
    CHECK(std::abs(top[2] - 128) <= 2);
    const auto [fx, fy] = pixel_of(f, {0, 0.5f, 0.5f});  // its front: +z
    CHECK(normals.pixel(fx, fy)[2] >= 253);
    f.debug = DebugView::Depth;
    const Image depth = render(scene, f);
    const Vec3 eye = eye_position(f.camera), fwd = normalize(f.camera.target - eye);
    for (const Vec3 p : {Vec3{0, 1, 0}, Vec3{-1.5f, 0, 1.5f}, Vec3{1.5f, 0, -2}}) {
        const auto [x, y] = pixel_of(f, p);
        const float expected = 255 * dot(p - eye, fwd) / f.camera.far;
        CHECK(std::abs(depth.pixel(x, y)[0] - expected) <= 2.5f);
    }
    CHECK(depth.pixel(0, 0)[0] == 255);  // nothing there: the far plane
}

TEST_CASE("cascades keep the near shadows of a long scene sharp", "[gl][shadow][csm]") {
    // Reference: one scene-wide 4096^2 map. Cascaded 512^2 tiles must be much closer to it in the
    // lower half of the frame (the near posts' shadows) than one scene-wide 512^2 map.
    const Scene scene = test::scene_of(test::long_scene());
    FrameOptions f = test::frame_at(0, -15, 6, {0, 0.5f, -6}, 128);
    f.camera = fit_clip_planes(f.camera, scene.mesh, 1.0f);
    f.lights = {light("dir:0.5,-1,-0.3,2.5,shadow")};
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    auto frame_with = [&](std::uint32_t size, int cascades) {
        FrameOptions g = f;
        g.shadow_map_size = size;
        g.max_cascades = cascades;
        auto img = (*r)->render(g);
        REQUIRE(img.ok());
        return *img;
    };
    const Image reference = frame_with(4096, 1), cascaded = frame_with(512, 4), single = frame_with(512, 1);
    CHECK((*r)->stream(f).shadows.sun_cascades >= 3);
    auto near_error = [&](const Image& img) {
        double e = 0;
        for (std::uint32_t y = 64; y < 128; ++y)
            for (std::uint32_t x = 0; x < 128; ++x) {
                const double d = test::luminance(img, x, y) - test::luminance(reference, x, y);
                e += d * d;
            }
        return e;
    };
    const double ec = near_error(cascaded), es = near_error(single);
    INFO("squared luminance error, near half: cascaded " << ec << ", single " << es);
    CHECK(ec < 0.5 * es);
}
