// GGX: D is normalised (int D (n.h) dw = 1), sampled half vectors follow D (n.h), the basis is
// orthonormal.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "verve/gen_demo_hdr/ggx.h"

using namespace verve::ibl;

TEST_CASE("GGX D is normalised over the hemisphere", "[ggx]") {
    for (double alpha : {0.05, 0.2, 0.6, 1.0}) {
        // int_0^{pi/2} D(cos t) cos t sin t dt 2 pi, by the midpoint rule in cos t.
        const int steps = 200000;
        double sum = 0;
        for (int i = 0; i < steps; ++i) {
            const double c = (i + 0.5) / steps;
            sum += ggx_d(c, alpha) * c / steps;
        }
        CHECK(2 * std::numbers::pi * sum == Approx(1.0).epsilon(1e-3));
    }
}

TEST_CASE("sampled half vectors follow D(h)(n.h)", "[ggx]") {
    // The fraction of Hammersley samples with cos theta_h above c must match the CDF
    // 1 - P(cos < c) where P(tan^2 < T) = T / (alpha^2 + T).
    const float alpha = 0.3f;
    const std::uint32_t n = 4096;
    const double c = 0.98;
    std::uint32_t above = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        float u, v;
        hammersley(i, n, u, v);
        if (sample_ggx_half(u, v, alpha)[2] > c) ++above;
    }
    const double t2 = (1 - c * c) / (c * c);
    const double expected = t2 / (alpha * alpha + t2);
    CHECK(double(above) / n == Approx(expected).margin(2e-3));
}

TEST_CASE("orthonormal basis", "[ggx]") {
    for (const Vec3 n : {Vec3{0, 0, 1}, Vec3{0, 0, -1}, Vec3{0.6f, 0, 0.8f}, Vec3{0, -0.8f, -0.6f}}) {
        Vec3 t, b;
        orthonormal_basis(n, t, b);
        auto dot = [](const Vec3& a, const Vec3& c) { return a[0] * c[0] + a[1] * c[1] + a[2] * c[2]; };
        CHECK(dot(t, t) == Approx(1));
        CHECK(dot(b, b) == Approx(1));
        CHECK(dot(t, n) == Approx(0).margin(1e-6));
        CHECK(dot(b, n) == Approx(0).margin(1e-6));
        CHECK(dot(t, b) == Approx(0).margin(1e-6));
    }
}

TEST_CASE("the prefilter kernel's closed-form integral matches quadrature", "[ggx]") {
    for (double alpha : {0.02, 0.1, 0.4, 0.999, 1.0}) {
        const double a2 = alpha * alpha;
        // int K dl = 2 pi int_0^1 K(c) dc, midpoint rule in x = (1 + c) / 2 on a fine grid.
        const int steps = 2000000;
        double sum = 0;
        for (int i = 0; i < steps; ++i) {
            const double c = (i + 0.5) / steps;
            sum += prefilter_kernel(float(c), float(a2)) / steps;
        }
        CHECK(2 * std::numbers::pi * sum == Approx(prefilter_kernel_integral(a2)).epsilon(2e-3));
    }
}
