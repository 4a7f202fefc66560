// Deterministic low-discrepancy point sets for the fitter's integrals.
//
// A Hammersley set of n points, ((i + 1/2) / n, math::radical_inverse_2(i)), shifted modulo 1 by a
// fixed offset (a Cranley-Patterson rotation) so that two integrators with different offsets
// do not share points. Deterministic: the same points on every machine and thread count, which
// is what makes the tables reproducible byte for byte, and smooth from cell to cell (every cell
// sees the same quadrature, so the fit error does not flicker between neighbours).
#pragma once

#include <cstdint>
#include <utility>

#include "verve/math/sequence.h"

namespace verve::ltc_fit {

// Point i of n (precondition: i < n), rotated by (s1, s2) in [0, 1)^2. Both coordinates in [0, 1).
inline std::pair<double, double> hammersley(std::uint32_t i, std::uint32_t n, double s1 = 0, double s2 = 0) {
    double u1 = (static_cast<double>(i) + 0.5) / static_cast<double>(n) + s1;
    double u2 = math::radical_inverse_2(i) + s2;
    if (u1 >= 1) u1 -= 1;
    if (u2 >= 1) u2 -= 1;
    return {u1, u2};
}

}  // namespace verve::ltc_fit
