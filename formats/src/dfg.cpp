// The split-sum DFG integral with the height-correlated Smith G2 (see dfg.h).
#include "verve/formats/dfg.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "verve/math/sequence.h"

namespace verve::dfg {

namespace {

// Smith Lambda of GGX (Heitz 2014, eq. 72) for a direction at cos(theta) = c.
double smith_lambda(double c, double alpha2) {
    const double c2 = c * c;
    const double tan2 = std::max(0.0, 1.0 - c2) / std::max(c2, 1e-12);
    return 0.5 * (std::sqrt(1.0 + alpha2 * tan2) - 1.0);
}

// The GGX half vectors of one roughness in the frame n = +z (only x and z matter: the view lies
// in the xz plane). They do not depend on n.v, so a table row computes them once.
struct HalfVectors {
    double alpha2 = 0;
    std::vector<double> hx, hz;
};

HalfVectors half_vectors(double roughness, std::uint32_t samples) {
    const double r = std::clamp(roughness, 0.0, 1.0);
    const double alpha = std::max(1e-4, r * r);
    HalfVectors h;
    h.alpha2 = alpha * alpha;
    h.hx.resize(samples);
    h.hz.resize(samples);
    for (std::uint32_t i = 0; i < samples; ++i) {
        const double u1 = (i + 0.5) / samples, u2 = math::radical_inverse_2(i);
        // GGX half vector (Walter et al. eq. 35-36): cos^2(theta_h) = (1 - u) / (1 + (alpha^2 - 1) u).
        const double cos_h = std::sqrt((1.0 - u1) / (1.0 + (h.alpha2 - 1.0) * u1));
        const double sin_h = std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h));
        h.hx[i] = sin_h * std::cos(2.0 * std::numbers::pi * u2);
        h.hz[i] = cos_h;
    }
    return h;
}

std::array<double, 2> integrate_with(double n_dot_v, const HalfVectors& h) {
    const double nv = std::clamp(n_dot_v, 1e-4, 1.0);
    const double vx = std::sqrt(1.0 - nv * nv), vz = nv;
    const double lambda_v = smith_lambda(nv, h.alpha2);
    double scale = 0, bias = 0;
    for (std::size_t i = 0; i < h.hx.size(); ++i) {
        const double hx = h.hx[i], hz = h.hz[i];
        const double vh = vx * hx + vz * hz;
        const double lz = 2.0 * vh * hz - vz;  // l = reflect(-v, h)
        if (lz <= 0 || vh <= 0) continue;
        // pdf(l) = D (n.h) / (4 v.h), so f (n.l) / pdf = G2 (v.h) / ((n.h)(n.v)): D and 4 cancel.
        const double g2 = 1.0 / (1.0 + lambda_v + smith_lambda(lz, h.alpha2));
        const double g_vis = g2 * vh / (hz * nv);
        const double m = 1.0 - vh, m2 = m * m;
        const double fc = m2 * m2 * m;  // (1 - v.h)^5
        scale += (1.0 - fc) * g_vis;
        bias += fc * g_vis;
    }
    const double n = double(h.hx.size());
    return {scale / n, bias / n};
}

}  // namespace

std::array<double, 2> integrate(double n_dot_v, double roughness, std::uint32_t samples) {
    return integrate_with(n_dot_v, half_vectors(roughness, samples));
}

void table_row(std::uint32_t size, std::uint32_t y, std::uint32_t samples, float* out) {
    const HalfVectors h = half_vectors((y + 0.5) / size, samples);
    for (std::uint32_t x = 0; x < size; ++x) {
        const auto e = integrate_with((x + 0.5) / size, h);
        out[2 * x] = float(e[0]);
        out[2 * x + 1] = float(e[1]);
    }
}

std::vector<float> table(std::uint32_t size, std::uint32_t samples) {
    std::vector<float> out(std::size_t(size) * size * 2);
    for (std::uint32_t y = 0; y < size; ++y) table_row(size, y, samples, &out[std::size_t(y) * size * 2]);
    return out;
}

}  // namespace verve::dfg
