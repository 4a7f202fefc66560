// The horizon-clipped sphere form factor channel against its closed-form limits.
#include <catch2/catch.hpp>

#include <cmath>

#include "verve/ltc_fit/sphere_form_factor.h"

using namespace verve::ltc_fit;

TEST_CASE("sphere form factor: unclipped, fully hidden and half-space limits", "[ltc_fit][form_factor]") {
    // A small sphere above the horizon is not clipped: FF = z sin^2(s), the ratio is z.
    CHECK(sphere_form_factor_ratio(0.8, 0.01) == Approx(0.8).epsilon(1e-4));
    CHECK(sphere_form_factor_ratio(0.8, 0.3) == Approx(0.8).epsilon(1e-4));  // 0.8 > sin(s): still above
    CHECK(sphere_form_factor_ratio(-0.8, 0.3) == Approx(0.0).margin(1e-6));
    CHECK(sphere_form_factor_ratio(0.5, 0.0) == 0.5);
    // A hemisphere-sized cap (|F| = 1) about the normal is the whole hemisphere; about a
    // horizon direction it is a lune of 90 degrees, which holds half of the cosine's energy.
    CHECK(sphere_form_factor_ratio(1.0, 1.0) == Approx(1.0).epsilon(1e-4));
    CHECK(sphere_form_factor_ratio(0.0, 1.0) == Approx(0.5).epsilon(1e-4));
    // Monotone in z; in [0, 1].
    double last = -1;
    for (int i = 0; i <= 20; ++i) {
        const double r = sphere_form_factor_ratio(-1.0 + i * 0.1, 0.5);
        CHECK(r >= last - 1e-12);
        CHECK(r >= 0);
        CHECK(r <= 1);
        last = r;
    }
}
