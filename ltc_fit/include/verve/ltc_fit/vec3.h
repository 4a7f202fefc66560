// A minimal double-precision 3-vector for the fitter's math (no SIMD, no aliasing tricks).
//
// All of ltc_fit computes in double: the lobes of small GGX alpha have densities near 1/alpha^2
// (1e8 at the minimum alpha), and the fit compares two such densities sample by sample.
#pragma once

#include <cmath>

namespace verve::ltc_fit {

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
// Precondition: a is not the zero vector.
inline Vec3 normalize(Vec3 a) { return (1.0 / length(a)) * a; }

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace verve::ltc_fit
