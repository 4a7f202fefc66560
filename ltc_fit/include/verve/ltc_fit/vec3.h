// The fitter's double-precision 3-vector: common/'s math::Vec3 (no SIMD, no aliasing tricks).
//
// All of ltc_fit computes in double: the lobes of small GGX alpha have densities near 1/alpha^2
// (1e8 at the minimum alpha), and the fit compares two such densities sample by sample.
#pragma once

#include "verve/math/vec3.h"

namespace verve::ltc_fit {

using Vec3 = math::Vec3<double>;
using math::cross;
using math::dot;
using math::length;
using math::normalize;  // the zero vector stays zero (common/'s vec3.h); callers never pass it

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace verve::ltc_fit
