// Cube geometry: face mapping round trips, solid angles sum to 4 pi, mips preserve the integral,
// the sampler is seamless, layouts are exact permutations.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "cube_fill.h"
#include "verve/gen_demo_hdr/cube.h"
#include "verve/gen_demo_hdr/projection.h"

using namespace verve::ibl;

TEST_CASE("texel directions map back to their texel", "[cube]") {
    const std::uint32_t n = 8;
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const FaceCoord fc = direction_to_face(texel_direction(f, n, x, y));
                REQUIRE(fc.face == f);
                CHECK(int((fc.a + 1) * 0.5f * n) == int(x));
                CHECK(int((fc.b + 1) * 0.5f * n) == int(y));
            }
}

TEST_CASE("faces follow the GL table", "[cube]") {
    // The centre of each face looks down its axis; +X's s axis runs toward -Z, +Y's t toward +Z.
    const Vec3 px = face_direction(0, 0, 0);
    CHECK(px[0] == Approx(1));
    CHECK(face_direction(0, 1, 0)[2] < 0);
    CHECK(face_direction(2, 0, 1)[2] > 0);
    CHECK(face_direction(4, 0, 1)[1] < 0);
    CHECK(face_direction(5, 0, 0)[2] == Approx(-1));
}

TEST_CASE("texel solid angles sum to 4 pi", "[cube]") {
    for (std::uint32_t n : {1u, 2u, 7u, 64u}) {
        double sum = 0;
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) sum += texel_solid_angle(n, x, y);
        CHECK(6 * sum == Approx(4 * std::numbers::pi).epsilon(1e-12));
    }
}

TEST_CASE("downsampling preserves the integral", "[cube]") {
    CubeMap c(16);
    for (std::size_t i = 0; i < c.rgb.size(); ++i) c.rgb[i] = float((i * 2654435761u) % 1000) / 100.0f;
    const auto before = cube_integral(c);
    const auto mips = build_mip_chain(c);
    REQUIRE(mips.size() == 5);
    for (const CubeMap& m : mips) {
        const auto after = cube_integral(m);
        for (int ch = 0; ch < 3; ++ch) CHECK(after[std::size_t(ch)] == Approx(before[std::size_t(ch)]).epsilon(1e-6));
    }
}

TEST_CASE("bilinear lookups are continuous across face edges and corners", "[cube]") {
    // A smooth function of direction sampled on an 8^2 cube: lookups on either side of an edge or
    // corner must agree to the resolution of the map.
    const CubeMap c = test::cube_of(8, [](const Vec3& d) { return Vec3{1 + d[0], 1 + d[1], 1 + d[2]}; });
    const CubeSampler s(std::vector<CubeMap>{c});
    for (const Vec3 d : {Vec3{1, 1, 0.3f}, Vec3{1, -0.2f, 1}, Vec3{-1, 1, 1}, Vec3{0.4f, -1, -1}, Vec3{1, 1, 1}}) {
        const float e = 1e-4f;
        const Vec3 a = s.bilinear({d[0] + e, d[1], d[2]}, 0);
        const Vec3 b = s.bilinear({d[0], d[1] + e, d[2] - e}, 0);
        for (int ch = 0; ch < 3; ++ch) CHECK(std::fabs(a[std::size_t(ch)] - b[std::size_t(ch)]) < 0.12f);
    }
}

TEST_CASE("strips and crosses are exact permutations onto GL faces", "[cube][projection]") {
    const std::uint32_t n = 4;
    for (Layout layout :
         {Layout::StripHorizontal, Layout::StripVertical, Layout::CrossHorizontal, Layout::CrossVertical}) {
        const std::uint32_t w = layout == Layout::StripHorizontal   ? 6 * n
                                : layout == Layout::StripVertical   ? n
                                : layout == Layout::CrossHorizontal ? 4 * n
                                                                    : 3 * n;
        const std::uint32_t h = layout == Layout::StripHorizontal   ? n
                                : layout == Layout::StripVertical   ? 6 * n
                                : layout == Layout::CrossHorizontal ? 3 * n
                                                                    : 4 * n;
        REQUIRE(detect_layout(w, h) == layout);
        Image im(w, h);
        for (std::size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = float(i + 1);
        const CubeMap c = layout_to_cube(im, layout);
        REQUIRE(c.size == n);
        bool all_set = true;
        for (float v : c.rgb) all_set = all_set && v > 0;
        CHECK(all_set);
    }
    // The horizontal cross's +Z cell is the GL +Z face as is.
    Image im(16, 12);
    im.rgb[(std::size_t(4) * 16 + 4) * 3] = 7.0f;  // cell (1,1) texel (0,0)
    const CubeMap c = layout_to_cube(im, Layout::CrossHorizontal);
    CHECK(c.rgb[c.texel_index(4, 0, 0)] == 7.0f);
}

TEST_CASE("equirect mapping round trips and integrates exactly", "[projection]") {
    for (float u : {0.1f, 0.5f, 0.9f})
        for (float v : {0.05f, 0.5f, 0.95f}) {
            float u2, v2;
            direction_to_equirect(equirect_direction(u, v), u2, v2);
            CHECK(u2 == Approx(u).margin(1e-5));
            CHECK(v2 == Approx(v).margin(1e-5));
        }
    // The centre looks down -Z, the top row is +Y.
    CHECK(equirect_direction(0.5f, 0.5f)[2] == Approx(-1));
    CHECK(equirect_direction(0.5f, 0.0f)[1] == Approx(1));
    Image one(64, 32);
    for (float& v : one.rgb) v = 1.0f;
    CHECK(equirect_integral(one)[0] == Approx(4 * std::numbers::pi));
    const CubeMap c = equirect_to_cube(one, 8);
    for (float v : c.rgb) CHECK(v == Approx(1.0f));
}

TEST_CASE("halving an equirect keeps its integral, and large ones are reduced to under 16x the cube", "[projection]") {
    // A sky gradient with one bright texel near the pole, where rows differ most in solid angle.
    Image im(256, 128);
    for (std::uint32_t y = 0; y < im.height; ++y)
        for (std::uint32_t x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c)
                im.rgb[(std::size_t(y) * im.width + x) * 3 + std::size_t(c)] = 0.1f + float(y) / 64.0f + float(c);
    im.rgb[(std::size_t(3) * im.width + 17) * 3] = 5e4f;
    const Image half = halve_equirect(im);
    REQUIRE(half.width == 128);
    REQUIRE(half.height == 64);
    const auto e = equirect_integral(im), eh = equirect_integral(half);
    for (int c = 0; c < 3; ++c) CHECK(eh[std::size_t(c)] == Approx(e[std::size_t(c)]).epsilon(1e-6));
    // 256 wide for a face of 8 is 32x: halved twice (to 8x); for 16 (16x) once; for 32 (8x) not at all.
    CHECK(reduce_equirect_for(im, 8)->width == 64);
    CHECK(reduce_equirect_for(im, 16)->width == 128);
    CHECK_FALSE(reduce_equirect_for(im, 32).has_value());
    // The reduced input gives the same cube energy as the full one, within the resampling's error.
    const double full = cube_integral(equirect_to_cube(im, 8))[1];
    const double reduced = cube_integral(equirect_to_cube(*reduce_equirect_for(im, 8), 8))[1];
    CHECK(reduced == Approx(full).epsilon(1e-3));
}
