// Test helper: brute-force visibility of a rectangle from the origin, for the polygon-integral tests.
#pragma once

#include <cmath>

#include "verve/ltc_fit/vec3.h"

namespace verve::ltc_fit::test {

// Does the ray from the origin along d cross the parallelogram corner + s e1 + t e2, s, t in [0,1]?
inline bool hits(Vec3 d, Vec3 corner, Vec3 e1, Vec3 e2) {
    const Vec3 n = cross(e1, e2);
    const double dn = dot(d, n);
    if (std::fabs(dn) < 1e-300) return false;
    const double k = dot(corner, n) / dn;
    if (k <= 0) return false;
    const Vec3 p = k * d - corner;
    const double s = dot(cross(p, e2), n) / dot(n, n), t = dot(cross(e1, p), n) / dot(n, n);
    return s >= 0 && s <= 1 && t >= 0 && t <= 1;
}

}  // namespace verve::ltc_fit::test
