// Small 3-vector math shared by every part: a plain struct of three scalars (float in the runtime
// and MikkTSpace, double in ltc_fit) and the same operations on std::array<T, 3> (the glTF
// stages' node math). Header-only; every function is pure and thread-safe.
//
// The expressions are written once here so that every part rounds alike: dot is
// a.x b.x + a.y b.y + a.z b.z left to right, length is sqrt(dot(a, a)), normalize multiplies by
// the reciprocal of the length (the reference mikktspace.c does the same, and the runtime's
// shaders' normalize is specified so).
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

namespace verve::math {

template <class T>
struct Vec3 {
    T x = 0, y = 0, z = 0;
};

template <class T>
constexpr Vec3<T> operator+(Vec3<T> a, Vec3<T> b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
constexpr Vec3<T> operator-(Vec3<T> a, Vec3<T> b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
// Scalar products, either side (the same rounding: IEEE multiplication commutes). The scalar is
// not deduced, so that 2 * v converts 2 to T.
template <class T>
constexpr Vec3<T> operator*(std::type_identity_t<T> s, Vec3<T> a) {
    return {s * a.x, s * a.y, s * a.z};
}
template <class T>
constexpr Vec3<T> operator*(Vec3<T> a, std::type_identity_t<T> s) {
    return {a.x * s, a.y * s, a.z * s};
}
template <class T>
constexpr T dot(Vec3<T> a, Vec3<T> b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T length(Vec3<T> a) {
    return std::sqrt(dot(a, a));
}
// a / |a|; the zero vector stays the zero vector (callers that need a direction check first).
template <class T>
Vec3<T> normalize(Vec3<T> a) {
    const T l = length(a);
    return l > 0 ? (T(1) / l) * a : a;
}

// The same on std::array<T, 3>, element 0 as x.
template <class T>
constexpr T dot(const std::array<T, 3>& a, const std::array<T, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
constexpr std::array<T, 3> cross(const std::array<T, 3>& a, const std::array<T, 3>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
T length(const std::array<T, 3>& a) {
    return std::sqrt(dot(a, a));
}

}  // namespace verve::math
