// Moments and lobe error of one table cell; see lobe_error.h.
#include "verve/ltc_fit/lobe_error.h"

#include <cassert>
#include <cmath>

#include "verve/ltc_fit/sequence.h"

namespace verve::ltc_fit {

Moments integrate_moments(const GgxLobe& lobe, std::uint32_t samples) {
    assert(samples > 0);
    double mag = 0, fres = 0;
    const Vec3 v = lobe.view();
    for (std::uint32_t i = 0; i < samples; ++i) {
        const auto [u1, u2] = hammersley(i, samples);
        Vec3 h;
        const Vec3 l = lobe.sample(u1, u2, &h);
        const double w = lobe.weight(l);  // f / pdf = G2 / G1
        if (w <= 0) continue;
        const double c = std::max(0.0, 1.0 - dot(v, h));
        const double c2 = c * c;
        mag += w;
        fres += w * c2 * c2 * c;
    }
    return {mag / samples, fres / samples};
}

double horizon_energy(const LtcParams& p) {
    const double n = std::sqrt(p.m00 * p.m00 + p.m20 * p.m20);
    if (n <= 0) return 0.5;
    return 0.5 * (1.0 - p.m00 / n);
}

LobeError::LobeError(const GgxLobe& lobe, double magnitude, std::uint32_t samples, double shift)
    : lobe_(lobe), inv_m_(1.0 / magnitude), n_(samples) {
    assert(magnitude > 0 && samples > 0);
    ggx_.reserve(samples);
    cosine_.reserve(samples);
    // Two different rotations of the point set for the two techniques, so that their points
    // are not the images of each other.
    const double s1 = shift, s2 = std::fmod(shift + 0.5, 1.0);
    for (std::uint32_t i = 0; i < samples; ++i) {
        const auto [u1, u2] = hammersley(i, samples, s1, s1);
        const Vec3 l = lobe_.sample(u1, u2);
        ggx_.push_back({l, lobe_.eval(l) * inv_m_, lobe_.pdf(l)});
        const auto [w1, w2] = hammersley(i, samples, s2, s2);
        const double r = std::sqrt(w1);
        const double phi = 2.0 * kPi * w2;
        cosine_.push_back({r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - w1))});
    }
}

double LobeError::operator()(const LtcParams& p) const {
    const Ltc ltc(p);
    const double det_inv = Ltc::det(p);
    double sum = 0;
    // Technique 1: the GGX samples, fixed for the cell.
    for (const GgxSample& s : ggx_) {
        const double d = ltc.eval(s.l);
        const double denom = s.pdf + d;
        if (denom > 0) sum += std::fabs(s.f_over_m - d) / denom;
    }
    // Technique 2: the LTC's samples, the cosine points mapped by M. For w = M wo / |M wo| the
    // density is D(w) = (wo.z / pi) det(M^-1) |M wo|^3 (ltc.cpp), so no second product.
    const Vec3 v = lobe_.view();
    const double alpha = lobe_.alpha();
    for (const Vec3& wo : cosine_) {
        const Vec3 m = ltc.apply(wo);
        const double len = length(m);
        const double d = wo.z / kPi * det_inv * len * len * len;
        const Vec3 w = (1.0 / len) * m;
        // The GGX density and value at w, sharing D(h): pdf = G1(v) D / (4 v.z) and
        // f = G2 D / (4 v.z).
        double f = 0, pdf = 0;
        const Vec3 s = v + w;
        const double s2 = dot(s, s);
        if (s2 > 0) {
            const double dh = ggx_d(alpha, (1.0 / std::sqrt(s2)) * s);
            pdf = lobe_.pdf_from_d(dh);
            if (w.z > 0) f = lobe_.eval_from_d(dh, w) * inv_m_;
        }
        const double denom = pdf + d;
        if (denom > 0) sum += std::fabs(f - d) / denom;
    }
    return sum / n_;
}

}  // namespace verve::ltc_fit
