// GGX distribution, Hammersley points and prefilter samples (see ggx.h for the references).
#include "verve/gen_demo_hdr/ggx.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "verve/math/sequence.h"

namespace verve::ibl {

double ggx_d(double cos_h, double alpha) {
    const double a2 = alpha * alpha;
    const double den = cos_h * cos_h * (a2 - 1.0) + 1.0;
    return a2 / (std::numbers::pi * den * den);
}

double lobe_fwhm(float roughness) {
    const double alpha = alpha_from_roughness(roughness);
    return 4.0 * std::atan(alpha * std::sqrt(std::sqrt(2.0) - 1.0));
}

double prefilter_kernel_integral(double alpha2) {
    const double a = alpha2 - 1.0;
    if (std::fabs(a) < 1e-9) return 4.0 * std::numbers::pi * ((1.0 - 1.0) - (0.25 - 0.5));
    auto f = [a](double x) { return 2.0 / (a * a) * std::log(a * x + 1.0) + (2.0 / a + 1.0) / (a * (a * x + 1.0)); };
    return 4.0 * std::numbers::pi * (f(1.0) - f(0.5));
}

void hammersley(std::uint32_t i, std::uint32_t n, float& u, float& v) {
    u = float(double(i) / double(n));
    v = float(math::radical_inverse_2(i));
}

Vec3 sample_ggx_half(float u, float v, float alpha) {
    const double a2 = double(alpha) * alpha;
    const double cos2 = (1.0 - u) / (1.0 + (a2 - 1.0) * u);
    const double cos_t = std::sqrt(cos2);
    const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos2));
    const double phi = 2.0 * std::numbers::pi * v;
    return {float(sin_t * std::cos(phi)), float(sin_t * std::sin(phi)), float(cos_t)};
}

void orthonormal_basis(const Vec3& n, Vec3& t, Vec3& b) {
    const float sign = std::copysign(1.0f, n[2]);
    const float a = -1.0f / (sign + n[2]);
    const float bb = n[0] * n[1] * a;
    t = {1.0f + sign * n[0] * n[0] * a, sign * bb, -sign * n[0]};
    b = {bb, sign + n[1] * n[1] * a, -n[1]};
}

std::vector<LocalSample> ggx_local_samples(float alpha, std::uint32_t count) {
    std::vector<LocalSample> out;
    out.reserve(count);
    for (std::uint32_t i = 0; i < count; ++i) {
        float u, v;
        hammersley(i, count, u, v);
        const Vec3 h = sample_ggx_half(u, v, alpha);
        // l = reflect(-v, h) with v = n = +Z: l = 2 (n.h) h - n.
        const double hz = h[2];
        const Vec3 l = {float(2 * hz * h[0]), float(2 * hz * h[1]), float(2 * hz * hz - 1)};
        if (l[2] <= 0.0f) continue;
        const double pdf = ggx_d(hz, alpha) / 4.0;
        out.push_back({l, l[2], float(std::log2(1.0 / (double(count) * pdf)))});
    }
    return out;
}

}  // namespace verve::ibl
