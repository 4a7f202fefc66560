// One cell's fit: the small-alpha limit, normal incidence, and the stiff corners.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "directions.h"
#include "verve/ltc_fit/fit.h"
#include "verve/ltc_fit/lobe_error.h"

using namespace verve::ltc_fit;
using verve::ltc_fit::test::view;

namespace {

bool finite(const LtcParams& p) {
    return std::isfinite(p.m00) && std::isfinite(p.m20) && std::isfinite(p.m02) && std::isfinite(p.m22);
}

}  // namespace

TEST_CASE("the small-alpha guess maps the cosine's axis to the mirror direction", "[ltc_fit][fit]") {
    for (double theta : {0.0, 30.0, 70.0, 89.5}) {
        const Vec3 v = view(theta);
        const Ltc ltc(small_alpha_guess(0.01, v));
        const Vec3 axis = normalize(ltc.apply({0, 0, 1}));
        CHECK(axis.x == Approx(-v.x).margin(1e-12));
        CHECK(axis.z == Approx(v.z).margin(1e-12));
    }
}

TEST_CASE("at N.V = 1 the fitted m22 is about 2 alpha for small alpha", "[ltc_fit][fit]") {
    const FitSettings settings;
    for (double alpha : {1e-4, 1e-3, 0.01, 0.04}) {
        const LtcParams start{1, 0, 0, alpha};  // deliberately off by 2x
        const CellFit f = fit_cell(alpha, {0, 0, 1}, std::span<const LtcParams>(&start, 1), true, settings);
        INFO("alpha " << alpha << " m22 " << f.params.m22);
        CHECK(f.params.m00 == 1.0);
        CHECK(f.params.m20 == 0.0);
        CHECK(f.params.m02 == 0.0);
        CHECK(f.params.m22 / (2.0 * alpha) == Approx(1.0).margin(0.1));
        CHECK(f.error < 0.01);
        CHECK(f.magnitude == Approx(1.0).margin(0.01));  // G2 -> 1 for smooth surfaces
    }
}

TEST_CASE("the fit improves on its start and stays a valid LTC in the stiff corners", "[ltc_fit][fit]") {
    const FitSettings settings;
    struct Case {
        double alpha, theta;
    };
    for (const Case c : {Case{1e-4, 45.0}, Case{1e-4, 89.5}, Case{1.0, 0.0}, Case{1.0, 89.5}, Case{0.09, 75.0}}) {
        const Vec3 v = view(c.theta);
        const std::array<LtcParams, 2> starts{LtcParams{}, small_alpha_guess(c.alpha, v)};
        const CellFit f = fit_cell(c.alpha, v, starts, c.theta == 0.0, settings);
        INFO("alpha " << c.alpha << " theta " << c.theta << " error " << f.error);
        CHECK(finite(f.params));
        CHECK(Ltc::det(f.params) > 0);
        CHECK(std::isfinite(f.magnitude));
        CHECK(f.magnitude > 0);
        CHECK(f.magnitude <= 1.0);
        const GgxLobe lobe(c.alpha, v);
        const LobeError err(lobe, f.magnitude, settings.samples);
        CHECK(f.error <= std::min(err(starts[0]), err(starts[1])) + 1e-12);
        CHECK(f.error < 2.0);
    }
}

TEST_CASE("the warm-started fit ends on the optimum that many starts find", "[ltc_fit][fit]") {
    // Evidence behind docs/ltc.md's claim that the remaining error is the LTC family's: starts
    // scattered by 20% around the fit, optimised with 4x the quadrature, find nothing better.
    const FitSettings settings;
    struct Case {
        double alpha, theta;
    };
    for (const Case c : {Case{0.1575, 25.9}, Case{0.00907, 81.2}}) {
        const Vec3 v = view(c.theta);
        const LtcParams guess = small_alpha_guess(c.alpha, v);
        const CellFit f = fit_cell(c.alpha, v, std::span<const LtcParams>(&guess, 1), false, settings);
        FitSettings strong = settings;
        strong.samples = 1024;
        strong.max_evals = 1500;
        strong.restarts = 8;
        std::array<LtcParams, 8> starts{};
        const LtcParams& p = f.params;
        for (std::size_t k = 0; k < starts.size(); ++k) {
            const double s = (k % 2 ? 0.2 : -0.2), u = (k / 2 % 2 ? 0.2 : -0.2), w = (k / 4 ? 0.2 : -0.2);
            starts[k] = {p.m00 * (1 + s), p.m20 + 0.2 * w * std::fabs(p.m02), p.m02 * (1 + u), p.m22 * (1 + w)};
        }
        const CellFit best = fit_cell(c.alpha, v, starts, false, strong);
        // Both measured by an independent 16k-point reference.
        const GgxLobe lobe(c.alpha, v);
        const LobeError ref(lobe, integrate_moments(lobe, 1u << 15).magnitude, 1u << 14, 0.318);
        INFO("alpha " << c.alpha << " theta " << c.theta << ": fit " << ref(f.params) << ", many starts "
                      << ref(best.params));
        CHECK(ref(f.params) <= 1.02 * ref(best.params));
    }
}
