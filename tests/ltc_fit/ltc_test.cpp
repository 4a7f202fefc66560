// Linearly Transformed Cosines: the density, the sampler, the polygon integral and the
// horizon energy, each against brute force.
#include <catch2/catch.hpp>

#include "directions.h"
#include "ray_hits.h"

#include <array>
#include <cmath>

#include "verve/ltc_fit/lobe_error.h"
#include "verve/ltc_fit/ltc.h"
#include "verve/ltc_fit/sequence.h"

using namespace verve::ltc_fit;
using verve::ltc_fit::test::hits;
using verve::ltc_fit::test::uniform_sphere;

namespace {

const LtcParams kSkewed{0.7, -0.15, 0.35, 0.45};  // a grazing-like lobe with energy below the horizon

}  // namespace

TEST_CASE("an LTC density integrates to 1 over the sphere", "[ltc_fit][ltc]") {
    for (const LtcParams& p : {LtcParams{}, kSkewed, LtcParams{1.0, 0.0, 0.0, 3.0}}) {
        const Ltc ltc(p);
        const std::uint32_t n = 1u << 20;
        double sum = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const auto [u1, u2] = hammersley(i, n);
            sum += ltc.eval(uniform_sphere(u1, u2)) * 4.0 * kPi;
        }
        CHECK(sum / n == Approx(1.0).epsilon(0.005));
    }
}

TEST_CASE("the LTC sampler reports eval() of what it returns", "[ltc_fit][ltc]") {
    const Ltc ltc(kSkewed);
    for (std::uint32_t i = 0; i < 1000; ++i) {
        const auto [u1, u2] = hammersley(i, 1000);
        double d = 0;
        const Vec3 w = ltc.sample(u1, u2, &d);
        CHECK(std::fabs(length(w) - 1.0) < 1e-12);
        CHECK(d == Approx(ltc.eval(w)).epsilon(1e-9));
    }
}

TEST_CASE("the horizon energy's closed form matches sampling", "[ltc_fit][ltc]") {
    for (const LtcParams& p : {LtcParams{}, kSkewed, LtcParams{0.2, -0.3, 0.9, 0.1}}) {
        const Ltc ltc(p);
        const std::uint32_t n = 1u << 16;
        double below = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const auto [u1, u2] = hammersley(i, n);
            if (ltc.sample(u1, u2).z < 0) below += 1;
        }
        CHECK(horizon_energy(p) == Approx(below / n).margin(1e-3));
    }
}

TEST_CASE("the polygon integral matches a brute-force integral of the density", "[ltc_fit][ltc]") {
    const Ltc ltc(kSkewed);
    struct Quad {
        Vec3 corner, e1, e2;
    };
    const std::array<Quad, 4> quads{{
        {{-0.5, -0.5, 1.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}},  // overhead
        {{-2.0, -1.0, 0.2}, {0.0, 2.0, 0.0}, {0.0, 0.0, 1.5}},  // a wall on the mirror side
        {{0.5, 0.2, -0.3}, {1.0, 0.0, 0.0}, {0.0, 0.5, 1.0}},   // crossing the horizon
        {{-1.0, -3.0, 0.5}, {3.0, 0.0, 0.0}, {0.0, 6.0, 0.5}},  // large and tilted
    }};
    for (const Quad& q : quads) {
        const std::array<Vec3, 4> v{q.corner, q.corner + q.e1, q.corner + q.e1 + q.e2, q.corner + q.e2};
        const double analytic = ltc.polygon_integral(v);
        // Brute force: the fraction of the LTC's own samples that hit the quad.
        const std::uint32_t n = 1u << 18;
        double hit = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const auto [u1, u2] = hammersley(i, n);
            if (hits(ltc.sample(u1, u2), q.corner, q.e1, q.e2)) hit += 1;
        }
        CHECK(analytic == Approx(hit / n).margin(2e-3));
    }
}
