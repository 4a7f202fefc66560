// The prefilter: white furnace for every method, energy of a single very bright texel, agreement
// of importance sampling with brute force, thread-count independence.
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include <cmath>

#include "verve/gen_demo_hdr/prefilter.h"

using namespace verve::ibl;

namespace {

double luminance_energy(const CubeMap& c) {
    const auto e = cube_integral(c);
    return 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
}

}  // namespace

TEST_CASE("plans: level 0 copies, small levels brute force, roughness i / (levels - 1)", "[prefilter]") {
    const auto plan = plan_levels(256, 256, full_quality());
    REQUIRE(plan.size() == 9);
    CHECK(plan[0].method == Method::Copy);
    CHECK(plan[0].roughness == 0.0f);
    CHECK(plan[8].roughness == 1.0f);
    CHECK(plan[8].size == 1);
    CHECK(plan[1].method == Method::Importance);
    CHECK(plan[1].size == 128);
    CHECK(plan[2].samples > plan[1].samples);
    CHECK(plan[2].roughness == Approx(0.25));
    CHECK(plan[3].method == Method::Brute);
    CHECK(plan[3].brute_source == 64);
    // A narrow lobe on a small face would need a large brute-force source: sampled instead.
    const auto small = plan_levels(32, 64, full_quality());
    CHECK(small[1].method == Method::Importance);
}

TEST_CASE("white furnace: every level of every method stays at the constant", "[prefilter][furnace]") {
    CubeMap c(32);
    for (float& v : c.rgb) v = 0.75f;
    const PrefilterSource src(c);
    for (const Quality& q : {full_quality(), fast_quality()})
        for (const LevelPlan& p : plan_levels(32, 32, q)) {
            const CubeMap out = prefilter_level(src, p, q);
            float worst = 0;
            for (float v : out.rgb) worst = std::max(worst, std::fabs(v - 0.75f));
            INFO("level size " << p.size << " method " << method_name(p.method));
            CHECK(worst < 1e-3f * 0.75f);
        }
}

TEST_CASE("a single 1e5 texel on black keeps its energy at every level", "[prefilter][energy]") {
    CubeMap c(32);
    // Near a cube corner: the hardest place for seams and solid angles.
    float* p = &c.rgb[c.texel_index(0, 30, 1)];
    p[0] = p[1] = p[2] = 1e5f;
    const double e0 = luminance_energy(c);
    const PrefilterSource src(c);
    for (const LevelPlan& plan : plan_levels(32, 32, full_quality())) {
        const CubeMap out = prefilter_level(src, plan, full_quality());
        for (float v : out.rgb) REQUIRE(std::isfinite(v));
        INFO("level size " << plan.size << " roughness " << plan.roughness);
        CHECK(luminance_energy(out) == Approx(e0).epsilon(0.01));
    }
}

TEST_CASE("importance sampling agrees with brute force on a smooth environment", "[prefilter]") {
    CubeMap c(32);
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < 32; ++y)
            for (std::uint32_t x = 0; x < 32; ++x) {
                const Vec3 d = texel_direction(f, 32, x, y);
                float* q = &c.rgb[c.texel_index(f, x, y)];
                q[0] = 1.0f + d[0] * d[1] * 3, q[1] = 2.0f + 1.5f * d[2], q[2] = std::exp(2 * d[1]);
            }
    const PrefilterSource src(c);
    LevelPlan is{8, 0.5f, Method::Importance, 512, 0};
    LevelPlan bf{8, 0.5f, Method::Brute, 0, 32};
    const CubeMap a = prefilter_level(src, is, full_quality());
    const CubeMap b = prefilter_level(src, bf, full_quality());
    double err = 0, ref = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        err += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
        ref += b.rgb[i] * b.rgb[i];
    }
    CHECK(std::sqrt(err / ref) < 0.01);
}

TEST_CASE("output does not depend on the thread count", "[prefilter][determinism]") {
    CubeMap c(32);
    for (std::size_t i = 0; i < c.rgb.size(); ++i) c.rgb[i] = float((i * 2654435761u) % 977) / 97.0f;
    const PrefilterSource src(c);
    for (const LevelPlan& p : plan_levels(32, 32, full_quality())) {
        CubeMap one, many;
        tbb::task_arena(1).execute([&] { one = prefilter_level(src, p, full_quality()); });
        tbb::task_arena(2).execute([&] { many = prefilter_level(src, p, full_quality()); });
        CHECK(one.rgb == many.rgb);
    }
}
