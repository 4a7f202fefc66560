// SH projection, Lambert convolution and the non-negativity window (references in sh.h).
#include "verve/gen_demo_hdr/sh.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace verve::ibl {

std::array<float, 9> sh_basis(const Vec3& d) {
    const float x = d[0], y = d[1], z = d[2];
    // Ramamoorthi & Hanrahan 2001, eq. 3.
    return {0.282095f,
            0.488603f * y,
            0.488603f * z,
            0.488603f * x,
            1.092548f * x * y,
            1.092548f * y * z,
            0.315392f * (3.0f * z * z - 1.0f),
            1.092548f * x * z,
            0.546274f * (x * x - y * y)};
}

std::array<std::array<double, 3>, 9> sh_project(const CubeMap& radiance) {
    std::array<std::array<double, 3>, 9> acc{};
    const std::uint32_t n = radiance.size;
    const std::vector<float> omega = face_solid_angles(n);
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const std::array<float, 9> ylm = sh_basis(texel_direction(f, n, x, y));
                const double o = omega[std::size_t(y) * n + x];
                const float* p = &radiance.rgb[radiance.texel_index(f, x, y)];
                for (int i = 0; i < 9; ++i)
                    for (int c = 0; c < 3; ++c)
                        acc[std::size_t(i)][std::size_t(c)] += double(p[c]) * ylm[std::size_t(i)] * o;
            }
    return acc;
}

std::array<double, 3> sh_window_weights(double strength) {
    if (strength <= 0.0) return {1.0, 1.0, 1.0};
    if (strength >= 1.0) return {1.0, 0.5, 0.0};
    const double width = std::numbers::pi / std::asin(std::sqrt(strength));
    return {1.0, 0.5 * (1.0 + std::cos(std::numbers::pi / width)),
            0.5 * (1.0 + std::cos(2.0 * std::numbers::pi / width))};
}

ShCoeffs sh_lambert(const std::array<std::array<double, 3>, 9>& projected, double strength) {
    // A_l / pi (R&H eq. 8 divided by pi): 1, 2/3, 1/4.
    const double band_scale[3] = {1.0, 2.0 / 3.0, 0.25};
    const std::array<double, 3> w = sh_window_weights(strength);
    ShCoeffs out{};
    for (int i = 0; i < 9; ++i) {
        const int band = i == 0 ? 0 : (i < 4 ? 1 : 2);
        for (int c = 0; c < 3; ++c)
            out[std::size_t(i)][std::size_t(c)] =
                float(projected[std::size_t(i)][std::size_t(c)] * band_scale[band] * w[std::size_t(band)]);
    }
    return out;
}

float sh_eval(const ShCoeffs& sh, const Vec3& d, int channel) {
    const std::array<float, 9> ylm = sh_basis(d);
    float v = 0;
    for (int i = 0; i < 9; ++i) v += sh[std::size_t(i)][std::size_t(channel)] * ylm[std::size_t(i)];
    return v;
}

namespace {

bool non_negative(const ShCoeffs& sh, const std::vector<std::array<float, 9>>& basis) {
    for (const auto& ylm : basis)
        for (int c = 0; c < 3; ++c) {
            float v = 0;
            for (int i = 0; i < 9; ++i) v += sh[std::size_t(i)][std::size_t(c)] * ylm[std::size_t(i)];
            // A tolerance relative to the DC term absorbs float rounding of a flat expansion.
            if (v < -1e-6f * std::fabs(sh[0][std::size_t(c)])) return false;
        }
    return true;
}

}  // namespace

WindowedSh sh_irradiance(const CubeMap& radiance) {
    const auto projected = sh_project(radiance);
    constexpr std::uint32_t kTest = 32;
    std::vector<std::array<float, 9>> basis;
    basis.reserve(6 * kTest * kTest);
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < kTest; ++y)
            for (std::uint32_t x = 0; x < kTest; ++x) basis.push_back(sh_basis(texel_direction(f, kTest, x, y)));
    ShCoeffs sh = sh_lambert(projected, 0.0);
    if (non_negative(sh, basis)) return {sh, 0.0f};
    // Non-negativity is monotone enough in the strength for bisection; strength 1 always works.
    double lo = 0.0, hi = 1.0;
    while (hi - lo > 1e-4) {
        const double mid = 0.5 * (lo + hi);
        if (non_negative(sh_lambert(projected, mid), basis))
            hi = mid;
        else
            lo = mid;
    }
    return {sh_lambert(projected, hi), float(hi)};
}

}  // namespace verve::ibl
