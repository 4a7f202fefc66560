// Small vector and matrix helpers for the runtime (float, column-major like GLSL and vmesh).
// Header-only; every function is pure and thread-safe.
#pragma once

#include <array>
#include <cmath>

#include "verve/math/vec3.h"

namespace verve::runtime {

using Vec3 = math::Vec3<float>;  // common/'s vec3.h: +, -, scalar *, dot, cross, length, normalize
using math::cross;
using math::dot;
using math::length;
using math::normalize;  // the zero vector stays zero

// Column-major 4x4: element (row r, column c) is m[c * 4 + r].
using Mat4 = std::array<float, 16>;

inline Mat4 identity() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

inline Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            float s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    return r;
}

inline std::array<float, 4> transform(const Mat4& m, std::array<float, 4> v) {
    std::array<float, 4> r{};
    for (int row = 0; row < 4; ++row)
        r[row] = m[row] * v[0] + m[4 + row] * v[1] + m[8 + row] * v[2] + m[12 + row] * v[3];
    return r;
}

// Right-handed view matrix (camera looks down -z), as gluLookAt.
inline Mat4 look_at(Vec3 eye, Vec3 target, Vec3 up) {
    const Vec3 f = normalize(target - eye);
    const Vec3 s = normalize(cross(f, up));
    const Vec3 u = cross(s, f);
    return {s.x, u.x, -f.x, 0, s.y, u.y, -f.y, 0, s.z, u.z, -f.z, 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1};
}

// OpenGL clip space (z in [-1, 1]); fovy in radians.
inline Mat4 perspective(float fovy, float aspect, float near, float far) {
    const float f = 1.0f / std::tan(fovy / 2);
    return {f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, 2 * far * near / (near - far),
            0};
}

inline Mat4 orthographic(float l, float r, float b, float t, float n, float f) {
    return {2 / (r - l),
            0,
            0,
            0,
            0,
            2 / (t - b),
            0,
            0,
            0,
            0,
            -2 / (f - n),
            0,
            -(r + l) / (r - l),
            -(t + b) / (t - b),
            -(f + n) / (f - n),
            1};
}

}  // namespace verve::runtime
