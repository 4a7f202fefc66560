// The prefilter: the chain's plan, white furnace for every method, energy of a single very bright
// texel, Brute's near/far split and Importance against the plain sum, thread-count independence.
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include <cmath>

#include "cube_energy.h"
#include "cube_fill.h"
#include "verve/gen_demo_hdr/prefilter.h"

using namespace verve::ibl;
using verve::ibl::test::luminance_energy;

namespace {

double rel_rmse(const CubeMap& a, const CubeMap& b) {
    double err = 0, ref = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        err += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
        ref += b.rgb[i] * b.rgb[i];
    }
    return std::sqrt(err / ref);
}

// A smooth sky with a bright 2 x 2 spot near a cube edge (the near/far split's hard case).
CubeMap spot_sky(std::uint32_t n) {
    CubeMap c = test::cube_of(n, [](const Vec3& d) {
        return Vec3{1.0f + d[0] * d[1] * 3, 2.0f + 1.5f * d[2], std::exp(2 * d[1])};
    });
    for (std::uint32_t y = 10; y < 12; ++y)
        for (std::uint32_t x = n - 2; x < n; ++x)
            for (int k = 0; k < 3; ++k) c.rgb[c.texel_index(4, x, y) + std::size_t(k)] = 500.0f;
    return c;
}

}  // namespace

TEST_CASE("plans: the chain stops at the smallest face size, roughness i / (levels - 1)", "[prefilter]") {
    const auto plan = plan_levels(256, 16, 512, full_quality());
    REQUIRE(plan.size() == 5);
    CHECK(plan[0].method == Method::Copy);
    CHECK(plan[0].roughness == 0.0f);
    CHECK(plan[1].size == 128);
    CHECK(plan[1].roughness == Approx(0.25));
    CHECK(plan[4].roughness == 1.0f);
    CHECK(plan[4].size == 16);
    for (std::size_t i = 1; i < plan.size(); ++i) CHECK(plan[i].method == Method::Brute);
    CHECK(plan[1].brute_source == 64);  // 4 texels per lobe width (docs/ibl.md)
    CHECK(chain_levels(256, 1) == 9);
    CHECK(chain_levels(16, 16) == 2);  // the mirror and roughness 1 at least
    CHECK(chain_levels(1, 16) == 1);
    // A narrow lobe on a large face would need a source above brute_max_source: sampled instead.
    const auto large = plan_levels(2048, 16, 2048, full_quality());
    CHECK(large[1].method == Method::Importance);
    CHECK(large.back().size == 16);
}

TEST_CASE("white furnace: every level of every method stays at the constant", "[prefilter][furnace]") {
    CubeMap c(64);
    for (float& v : c.rgb) v = 0.75f;
    const PrefilterSource src(c);
    for (const Quality& q : {full_quality(), fast_quality()})
        for (const LevelPlan& p :
             {LevelPlan{32, 0.25f, Method::Brute, 0, 64}, LevelPlan{16, 0.5f, Method::Brute, 0, 16},
              LevelPlan{16, 0.5f, Method::Importance, 64, 0}, LevelPlan{64, 0, Method::Copy, 0, 0}}) {
            const CubeMap out = prefilter_level(src, p, q);
            float worst = 0;
            for (float v : out.rgb) worst = std::max(worst, std::fabs(v - 0.75f));
            INFO("level size " << p.size << " method " << method_name(p.method));
            CHECK(worst < 1e-3f * 0.75f);
        }
}

TEST_CASE("a single 1e5 texel on black keeps its energy at every level", "[prefilter][energy]") {
    CubeMap c(64);
    // Near a cube corner: the hardest place for seams and solid angles.
    float* p = &c.rgb[c.texel_index(0, 61, 2)];
    p[0] = p[1] = p[2] = 1e5f;
    const double e0 = luminance_energy(c);
    const PrefilterSource src(c);
    for (const LevelPlan& plan : plan_levels(64, 16, 64, full_quality())) {
        const CubeMap out = prefilter_level(src, plan, full_quality());
        for (float v : out.rgb) REQUIRE(std::isfinite(v));
        INFO("level size " << plan.size << " roughness " << plan.roughness);
        CHECK(luminance_energy(out) == Approx(e0).epsilon(0.01));
    }
}

TEST_CASE("Brute's near/far split and Importance agree with the plain brute-force sum", "[prefilter]") {
    const PrefilterSource src(spot_sky(64));
    Quality plain = full_quality();
    plain.cluster_min_source = 1u << 30;  // no clusters: every texel of the 64^2 source
    const LevelPlan level{32, 0.25f, Method::Brute, 0, 64};
    const CubeMap exact = prefilter_level(src, level, plain);
    const CubeMap split = prefilter_level(src, level, full_quality());
    CHECK(rel_rmse(split, exact) < 0.002);
    CHECK(rel_rmse(split, exact) > 0);  // the split did take place
    const CubeMap sampled = prefilter_level(src, LevelPlan{32, 0.25f, Method::Importance, 256, 0}, full_quality());
    CHECK(rel_rmse(sampled, exact) < 0.01);
}

TEST_CASE("output does not depend on the thread count", "[prefilter][determinism]") {
    CubeMap c(64);
    for (std::size_t i = 0; i < c.rgb.size(); ++i) c.rgb[i] = float((i * 2654435761u) % 977) / 97.0f;
    const PrefilterSource src(c);
    for (const LevelPlan& p :
         {LevelPlan{32, 0.25f, Method::Brute, 0, 64}, LevelPlan{16, 0.5f, Method::Importance, 32, 0}}) {
        CubeMap one, many;
        tbb::task_arena(1).execute([&] { one = prefilter_level(src, p, full_quality()); });
        tbb::task_arena(2).execute([&] { many = prefilter_level(src, p, full_quality()); });
        CHECK(one.rgb == many.rgb);
    }
}
