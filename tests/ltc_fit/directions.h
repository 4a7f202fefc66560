// Test helpers: directions for the brute-force integrals (uniform on the sphere) and views.
#pragma once

#include <algorithm>
#include <cmath>

#include "verve/ltc_fit/vec3.h"

namespace verve::ltc_fit::test {

// A uniform direction on the sphere from a point of [0,1)^2 (density 1 / 4pi).
inline Vec3 uniform_sphere(double u1, double u2) {
    const double z = 1.0 - 2.0 * u1, r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// The view direction at `theta_deg` from the normal, in the xz plane.
inline Vec3 view(double theta_deg) {
    const double t = theta_deg * kPi / 180.0;
    return {std::sin(t), 0.0, std::cos(t)};
}

}  // namespace verve::ltc_fit::test
