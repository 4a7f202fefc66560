// Linearly Transformed Cosines [HDHN16]; see ltc.h.
#include "verve/ltc_fit/ltc.h"

#include <array>
#include <cassert>
#include <cmath>

namespace verve::ltc_fit {

Ltc::Ltc(const LtcParams& p) : p_(p), det_inv_(det(p)) {
    assert(det_inv_ > 0);
    // The xz block of M^-1 is [[m00, m02], [m20, m22]]; M is its inverse (m11 stays 1).
    a_ = p.m22 / det_inv_;
    b_ = -p.m02 / det_inv_;
    c_ = -p.m20 / det_inv_;
    d_ = p.m00 / det_inv_;
}

Vec3 Ltc::apply_inverse(Vec3 w) const {
    return {p_.m00 * w.x + p_.m02 * w.z, w.y, p_.m20 * w.x + p_.m22 * w.z};
}

Vec3 Ltc::apply(Vec3 w) const {
    return {a_ * w.x + b_ * w.z, w.y, c_ * w.x + d_ * w.z};
}

double Ltc::eval(Vec3 w) const {
    // [HDHN16 eq. 1-2]: D(w) = Do(u / |u|) * |det M^-1| / |u|^3 with u = M^-1 w, and
    // Do(u / |u|) = max(0, u.z) / (pi |u|).
    const Vec3 u = apply_inverse(w);
    if (u.z <= 0) return 0;
    const double l2 = dot(u, u);
    return u.z * det_inv_ / (kPi * l2 * l2);
}

Vec3 Ltc::sample(double u1, double u2, double* density) const {
    // A cosine-distributed wo (Malley's method: a uniform disk point lifted to the hemisphere).
    const double r = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    const Vec3 wo{r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1))};
    const Vec3 m = apply(wo);
    const double len = length(m);
    // With w = M wo / |M wo|: M^-1 w = wo / |M wo|, so D(w) = (wo.z / pi) det(M^-1) |M wo|^3.
    if (density) *density = wo.z / kPi * det_inv_ * len * len * len;
    return (1.0 / len) * m;
}

double clipped_cosine_polygon_integral(std::span<const Vec3> vertices) {
    const std::size_t n = vertices.size();
    if (n < 3) return 0;
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 a = vertices[i];
        const Vec3 b = vertices[(i + 1) % n];
        const Vec3 c = cross(a, b);
        const double s = length(c);
        if (s <= 0) continue;  // a degenerate edge subtends no angle
        // The edge's angle as atan2(|a x b|, a.b): exact for short edges, where acos of a
        // normalised dot product loses half of the digits. Vertices need not be unit.
        sum += std::atan2(s, dot(a, b)) * (c.z / s);
    }
    return std::fabs(sum) / (2.0 * kPi);
}

double Ltc::polygon_integral(std::span<const Vec3> vertices) const {
    assert(vertices.size() >= 3 && vertices.size() <= 8);
    // Transform, then clip against the plane z = 0 (Sutherland-Hodgman): the plane passes
    // through the origin, so clipping before projecting onto the sphere is the same as after.
    std::array<Vec3, 8> in{};
    const std::size_t n = vertices.size();
    for (std::size_t i = 0; i < n; ++i) in[i] = apply_inverse(vertices[i]);
    std::array<Vec3, 9> out{};  // a convex clip adds at most one vertex
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 a = in[i];
        const Vec3 b = in[(i + 1) % n];
        const bool a_in = a.z >= 0, b_in = b.z >= 0;
        if (a_in && m < out.size()) out[m++] = a;
        if (a_in != b_in && m < out.size()) {
            const double t = a.z / (a.z - b.z);
            Vec3 x = a + t * (b - a);
            x.z = 0;
            out[m++] = x;
        }
    }
    return clipped_cosine_polygon_integral(std::span<const Vec3>(out.data(), m));
}

}  // namespace verve::ltc_fit
