// SH irradiance: the white furnace, an analytic linear environment, and the window that keeps a
// point light's irradiance non-negative.
#include <catch2/catch.hpp>

#include <cmath>

#include "cube_fill.h"
#include "verve/gen_demo_hdr/sh.h"

using namespace verve::ibl;

namespace {

// A grey cube map: f(direction) in every channel.
CubeMap fill(std::uint32_t n, float (*f)(const Vec3&)) {
    return test::cube_of(n, [f](const Vec3& d) {
        const float v = f(d);
        return Vec3{v, v, v};
    });
}

}  // namespace

TEST_CASE("white furnace: a constant 1 gives Lambert radiance 1 everywhere", "[sh]") {
    const WindowedSh sh = sh_irradiance(fill(16, [](const Vec3&) { return 1.0f; }));
    CHECK(sh.strength == 0.0f);
    for (const Vec3 d : {Vec3{1, 0, 0}, Vec3{0, -1, 0}, Vec3{0.6f, 0, 0.8f}})
        for (int c = 0; c < 3; ++c) CHECK(std::fabs(sh_eval(sh.sh, d, c) - 1.0f) < 1e-3f);
}

TEST_CASE("a linear environment matches Ramamoorthi-Hanrahan's A_1 = 2 pi / 3", "[sh]") {
    // L = 1 + z: irradiance pi + (2 pi / 3) n_z, Lambert radiance 1 + (2 / 3) n_z.
    const WindowedSh sh = sh_irradiance(fill(32, [](const Vec3& d) { return 1.0f + d[2]; }));
    CHECK(sh.strength == 0.0f);
    CHECK(sh_eval(sh.sh, {0, 0, 1}, 0) == Approx(1.0 + 2.0 / 3.0).epsilon(1e-3));
    CHECK(sh_eval(sh.sh, {0, 0, -1}, 1) == Approx(1.0 - 2.0 / 3.0).epsilon(1e-3));
    CHECK(sh_eval(sh.sh, {1, 0, 0}, 2) == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("a point-like light is windowed to non-negative irradiance", "[sh]") {
    CubeMap c(16);
    float* p = &c.rgb[c.texel_index(4, 8, 8)];
    p[0] = p[1] = p[2] = 1e5f;
    const WindowedSh sh = sh_irradiance(c);
    CHECK(sh.strength > 0.0f);
    CHECK(sh.strength <= 1.0f);
    // Check far denser than the search grid.
    float lowest = 1e30f;
    for (int face = 0; face < kFaces; ++face)
        for (std::uint32_t y = 0; y < 96; ++y)
            for (std::uint32_t x = 0; x < 96; ++x)
                lowest = std::min(lowest, sh_eval(sh.sh, texel_direction(face, 96, x, y), 0));
    CHECK(lowest >= -1e-5f * sh.sh[0][0]);
    // Windowing never touches the DC term: the mean irradiance is kept.
    const auto raw = sh_project(c);
    CHECK(sh.sh[0][0] == Approx(raw[0][0]).epsilon(1e-6));
}

TEST_CASE("window weights", "[sh]") {
    const auto none = sh_window_weights(0);
    CHECK(none[1] == 1.0);
    CHECK(none[2] == 1.0);
    const auto full = sh_window_weights(1);
    CHECK(full[1] == 0.5);
    CHECK(full[2] == 0.0);
    const auto half = sh_window_weights(0.5);
    CHECK(1 - half[2] == Approx(0.5));
}
