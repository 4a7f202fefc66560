// GGX with height-correlated Smith: normalisation, the sampler against its density, and the
// albedo against an independent quadrature.
#include <catch2/catch.hpp>

#include <cmath>

#include "directions.h"
#include "verve/ltc_fit/ggx.h"
#include "verve/ltc_fit/sequence.h"

using namespace verve::ltc_fit;
using verve::ltc_fit::test::uniform_sphere;
using verve::ltc_fit::test::view;

namespace {}  // namespace

TEST_CASE("GGX D is normalised: the projected microfacet area is 1", "[ltc_fit][ggx]") {
    for (double alpha : {0.05, 0.3, 1.0}) {
        // integral over the hemisphere of D(h) h.z dh, with h drawn from a cosine lobe
        // (density h.z / pi): the estimator is pi D(h). Low alpha needs many points.
        const std::uint32_t n = 1u << 20;
        double sum = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const auto [u1, u2] = hammersley(i, n);
            const double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
            const Vec3 h{r * std::cos(phi), r * std::sin(phi), std::sqrt(1.0 - u1)};
            sum += kPi * ggx_d(alpha, h);
        }
        CHECK(sum / n == Approx(1.0).epsilon(alpha < 0.1 ? 0.02 : 0.002));
    }
}

TEST_CASE("the visible-normal density integrates to 1 over the sphere", "[ltc_fit][ggx]") {
    for (double alpha : {0.2, 0.6, 1.0}) {
        for (double theta : {0.0, 45.0, 80.0}) {
            const GgxLobe lobe(alpha, view(theta));
            const std::uint32_t n = 1u << 18;
            double sum = 0;
            for (std::uint32_t i = 0; i < n; ++i) {
                const auto [u1, u2] = hammersley(i, n);
                sum += lobe.pdf(uniform_sphere(u1, u2)) * 4.0 * kPi;
            }
            INFO("alpha " << alpha << " theta " << theta);
            CHECK(sum / n == Approx(1.0).epsilon(0.01));
        }
    }
}

TEST_CASE("the sampler follows pdf() and weight() is eval() / pdf()", "[ltc_fit][ggx]") {
    const GgxLobe lobe(0.4, view(60.0));
    // The mean of a test function g(l) = l.x + 2 l.z^2 under sample() and by quadrature of pdf().
    const std::uint32_t n = 1u << 16;
    double by_sampling = 0, by_quadrature = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto [u1, u2] = hammersley(i, n);
        const Vec3 l = lobe.sample(u1, u2);
        CHECK(std::fabs(length(l) - 1.0) < 1e-9);
        by_sampling += l.x + 2.0 * l.z * l.z;
        if (l.z > 0) {
            const double pdf = lobe.pdf(l);
            REQUIRE(pdf > 0);
            CHECK(lobe.weight(l) == Approx(lobe.eval(l) / pdf).epsilon(1e-9));
        }
    }
    const std::uint32_t m = 1u << 20;
    for (std::uint32_t i = 0; i < m; ++i) {
        const auto [u1, u2] = hammersley(i, m);
        const Vec3 l = uniform_sphere(u1, u2);
        by_quadrature += (l.x + 2.0 * l.z * l.z) * lobe.pdf(l) * 4.0 * kPi;
    }
    CHECK(by_sampling / n == Approx(by_quadrature / m).margin(3e-3));
}

TEST_CASE("the albedo (G2/G1 weights) matches a quadrature of eval()", "[ltc_fit][ggx]") {
    for (double alpha : {0.25, 1.0}) {
        for (double theta : {10.0, 75.0}) {
            const GgxLobe lobe(alpha, view(theta));
            const std::uint32_t n = 1u << 14;
            double sampled = 0;
            for (std::uint32_t i = 0; i < n; ++i) {
                const auto [u1, u2] = hammersley(i, n);
                sampled += lobe.weight(lobe.sample(u1, u2));
            }
            // Quadrature over the upper hemisphere with uniform points (density 1 / 2pi).
            const std::uint32_t m = 1u << 20;
            double quad = 0;
            for (std::uint32_t i = 0; i < m; ++i) {
                const auto [u1, u2] = hammersley(i, m);
                const double z = 1.0 - u1, r = std::sqrt(1.0 - z * z), phi = 2.0 * kPi * u2;
                quad += lobe.eval({r * std::cos(phi), r * std::sin(phi), z}) * 2.0 * kPi;
            }
            INFO("alpha " << alpha << " theta " << theta);
            CHECK(sampled / n == Approx(quad / m).epsilon(0.01));
            CHECK(sampled / n <= 1.0);
        }
    }
}

TEST_CASE("the albedo at alpha = 1, N.V = 1 is 1 - ln 2", "[ltc_fit][ggx]") {
    // With alpha = 1, D = 1/pi and Lambda(l) = (1/l.z - 1)/2, so f cos = l.z / (2 pi (1 + l.z))
    // and the albedo is the integral of mu / (1 + mu) over [0, 1]: 1 - ln 2.
    const GgxLobe lobe(1.0, {0, 0, 1});
    const std::uint32_t n = 1u << 16;
    double sum = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto [u1, u2] = hammersley(i, n);
        sum += lobe.weight(lobe.sample(u1, u2));
    }
    CHECK(sum / n == Approx(1.0 - std::log(2.0)).epsilon(1e-3));
}

TEST_CASE("G2 is height-correlated Smith and the lobe is finite in the stiff limits", "[ltc_fit][ggx]") {
    const double alpha = 0.5;
    const Vec3 v = view(30.0), l = view(-50.0);
    CHECK(ggx_g2(alpha, v, l) == Approx(1.0 / (1.0 + ggx_lambda(alpha, v) + ggx_lambda(alpha, l))).epsilon(1e-12));
    // Lambda = (-1 + sqrt(1 + a^2 tan^2)) / 2 in its textbook form, where it is well conditioned.
    const double t2 = std::pow(std::tan(50.0 * kPi / 180.0), 2);
    CHECK(ggx_lambda(alpha, l) == Approx((-1.0 + std::sqrt(1.0 + alpha * alpha * t2)) / 2.0).epsilon(1e-12));
    // Tiny alpha near the mirror direction and a view 0.5 degrees above the horizon.
    const GgxLobe thin(1e-4, view(89.5));
    const Vec3 mirror{-thin.view().x, 0.0, thin.view().z};
    CHECK(std::isfinite(thin.eval(mirror)));
    CHECK(thin.eval(mirror) > 0);
    CHECK(std::isfinite(thin.pdf(mirror)));
    CHECK(thin.eval({0.0, 0.0, -1.0}) == 0);
}
