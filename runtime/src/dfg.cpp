// Split-sum DFG integration (Karis 2013, "Real Shading in Unreal Engine 4", section
// "Environment BRDF"), with the height-correlated Smith G2 of Heitz 2014 (eq. 99) in place of
// Karis's Schlick-GGX; importance sampling of the GGX normal distribution (Walter et al. 2007,
// eq. 35-36) over a Hammersley set, so the table is deterministic.
#include "verve/runtime/dfg.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace verve::runtime {

namespace {

float radical_inverse(std::uint32_t bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return static_cast<float>(static_cast<double>(bits) * 2.3283064365386963e-10);
}

// Smith Lambda for GGX (Heitz 2014, eq. 72), as a function of cos(theta).
double smith_lambda(double cos_theta, double alpha) {
    const double c2 = cos_theta * cos_theta;
    const double tan2 = std::max(0.0, 1.0 - c2) / std::max(c2, 1e-12);
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}

}  // namespace

std::array<float, 2> integrate_dfg(float n_dot_v, float roughness, std::uint32_t samples) {
    const double alpha = std::max(1e-4, static_cast<double>(roughness) * roughness);
    const double nv = std::clamp(static_cast<double>(n_dot_v), 1e-4, 1.0);
    // View in the xz plane, normal +z.
    const double vx = std::sqrt(1.0 - nv * nv), vz = nv;
    double scale = 0, bias = 0;
    for (std::uint32_t i = 0; i < samples; ++i) {
        const double u1 = (i + 0.5) / samples, u2 = radical_inverse(i);
        // GGX half vector: cos^2(theta_h) = (1 - u) / (1 + (alpha^2 - 1) u).
        const double cos_h = std::sqrt((1.0 - u1) / (1.0 + (alpha * alpha - 1.0) * u1));
        const double sin_h = std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h));
        const double phi = 2.0 * std::numbers::pi * u2;
        const double hx = sin_h * std::cos(phi), hz = cos_h;
        const double vh = vx * hx + vz * hz;
        const double lz = 2.0 * vh * hz - vz;  // l = reflect(-v, h)
        if (lz <= 0 || vh <= 0) continue;
        // pdf(l) = D * n.h / (4 v.h), so f * n.l / pdf = G2 * v.h / (n.h * n.v) (D and 4 cancel).
        const double g2 = 1.0 / (1.0 + smith_lambda(nv, alpha) + smith_lambda(lz, alpha));
        const double g_vis = g2 * vh / (hz * nv);
        const double fc = std::pow(1.0 - vh, 5.0);
        scale += (1.0 - fc) * g_vis;
        bias += fc * g_vis;
    }
    return {static_cast<float>(scale / samples), static_cast<float>(bias / samples)};
}

std::vector<std::array<float, 2>> make_dfg_table(std::uint32_t size, std::uint32_t samples) {
    std::vector<std::array<float, 2>> table(std::size_t{size} * size);
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x)
            table[x + std::size_t{size} * y] =
                integrate_dfg((static_cast<float>(x) + 0.5f) / static_cast<float>(size),
                              (static_cast<float>(y) + 0.5f) / static_cast<float>(size), samples);
    return table;
}

}  // namespace verve::runtime
