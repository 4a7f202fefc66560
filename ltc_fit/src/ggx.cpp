// GGX with height-correlated Smith masking-shadowing; see ggx.h for the references.
#include "verve/ltc_fit/ggx.h"

#include <algorithm>
#include <cassert>

namespace verve::ltc_fit {

double ggx_d(double alpha, Vec3 h) {
    if (h.z <= 0) return 0;
    // [WMLT07 eq. 33] D = a^2 / (pi (h.z^2 (a^2 - 1) + 1)^2). The bracket is rewritten as
    // a^2 h.z^2 + (h.x^2 + h.y^2): for small alpha and h near the normal, 1 - h.z^2 cancels
    // catastrophically in the textbook form while the sum of squares stays exact to rounding.
    const double a2 = alpha * alpha;
    const double s = a2 * h.z * h.z + (h.x * h.x + h.y * h.y);
    return a2 / (kPi * s * s);
}

double ggx_lambda(double alpha, Vec3 w) {
    assert(w.z > 0);
    // [H14 eq. 72] Lambda = (-1 + sqrt(1 + a^2 tan^2(theta))) / 2, evaluated as
    // x / (2 (1 + sqrt(1 + x))) with x = a^2 tan^2(theta): the same value without the
    // cancellation of sqrt(1 + x) - 1 when x is small (small alpha, directions near the normal).
    const double x = alpha * alpha * (w.x * w.x + w.y * w.y) / (w.z * w.z);
    return x / (2.0 * (1.0 + std::sqrt(1.0 + x)));
}

double ggx_g2(double alpha, Vec3 v, Vec3 l) {
    if (l.z <= 0) return 0;
    return 1.0 / (1.0 + ggx_lambda(alpha, v) + ggx_lambda(alpha, l));  // [H14 eq. 99]
}

GgxLobe::GgxLobe(double alpha, Vec3 v)
    : alpha_(alpha), v_(v), lambda_v_(ggx_lambda(alpha, v)), g1_v_(1.0 / (1.0 + lambda_v_)) {
    assert(alpha > 0 && v.z > 0);
}

double GgxLobe::eval(Vec3 l) const {
    if (l.z <= 0) return 0;
    const Vec3 h = normalize(v_ + l);
    const double g2 = 1.0 / (1.0 + lambda_v_ + ggx_lambda(alpha_, l));
    // f cos = D G2 / (4 v.z l.z) * l.z [WMLT07 eq. 20].
    return ggx_d(alpha_, h) * g2 / (4.0 * v_.z);
}

double GgxLobe::pdf(Vec3 l) const {
    const Vec3 s = v_ + l;
    if (dot(s, s) <= 0) return 0;  // l = -v: the reflection of no microfacet
    const Vec3 h = normalize(s);
    // D_v(h) = G1(v) max(0, v.h) D(h) / v.z [H18 eq. 1]; dl = 4 (v.h) dh for a reflection.
    return g1_v_ * ggx_d(alpha_, h) / (4.0 * v_.z);
}

double GgxLobe::weight(Vec3 l) const {
    if (l.z <= 0) return 0;
    return (1.0 + lambda_v_) / (1.0 + lambda_v_ + ggx_lambda(alpha_, l));
}

Vec3 GgxLobe::sample(double u1, double u2, Vec3* h_out) const {
    // [H18, listing 1], isotropic alpha. 1: the view in the hemisphere configuration.
    const Vec3 vh = normalize(Vec3{alpha_ * v_.x, alpha_ * v_.y, v_.z});
    // 2: an orthonormal basis around vh.
    const double lensq = vh.x * vh.x + vh.y * vh.y;
    const Vec3 t1 = lensq > 0 ? (1.0 / std::sqrt(lensq)) * Vec3{-vh.y, vh.x, 0} : Vec3{1, 0, 0};
    const Vec3 t2 = cross(vh, t1);
    // 3: a point of the projected area, the disk with its far half squeezed.
    const double r = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    const double p1 = r * std::cos(phi);
    double p2 = r * std::sin(phi);
    const double s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
    // 4: reprojection onto the hemisphere.
    const Vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    // 5: back to the ellipsoid configuration.
    const Vec3 h = normalize(Vec3{alpha_ * nh.x, alpha_ * nh.y, std::max(1e-300, nh.z)});
    if (h_out) *h_out = h;
    return 2.0 * dot(v_, h) * h - v_;
}

}  // namespace verve::ltc_fit
