// The procedural studio environment (see procedural.h).
#include "verve/gen_demo_hdr/procedural.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <numbers>
#include <vector>

#include <tbb/parallel_for.h>

#include "verve/gen_demo_hdr/projection.h"

namespace verve::ibl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Wrapped azimuth difference in radians.
double delta_azimuth(double a, double b) {
    double d = std::fmod(a - b + 3.0 * std::numbers::pi, 2.0 * std::numbers::pi) - std::numbers::pi;
    return d;
}

// A rounded-rectangle soft box centred at (az0, el0) with half extents (hw, hh) and a falloff of
// `soft` (degrees): 1 inside, 0 outside, times its colour.
struct SoftBox {
    double az0, el0, hw, hh, soft;
    double r, g, b;
};
constexpr SoftBox kBoxes[] = {
    {-40, 35, 18, 12, 3, 8.0, 7.2, 6.0},   // key: a large warm soft box up-left in front
    {65, 15, 14, 20, 5, 1.6, 1.8, 2.2},    // fill: a cooler, dimmer box right
    {150, 20, 2.5, 30, 1, 5.0, 5.0, 5.0},  // rims: two tall thin strips behind
    {-150, 20, 2.5, 30, 1, 5.0, 5.0, 5.0}, {0, 80, 40, 6, 2, 2.0, 2.0, 2.0},  // a white overhead panel
};
constexpr std::size_t kBoxCount = std::size(kBoxes);

// The box's signed horizontal and vertical distances (radians): each depends on one of azimuth and
// elevation only, so render_studio computes them once per column and per row.
double box_dx(const SoftBox& box, double az) {
    return std::fabs(delta_azimuth(az, box.az0 * kDeg)) * std::cos(box.el0 * kDeg) - box.hw * kDeg;
}
double box_dy(const SoftBox& box, double el) {
    return std::fabs(el - box.el0 * kDeg) - box.hh * kDeg;
}
double box_value(const SoftBox& box, double dx, double dy) {
    // dist >= max(dx, dy): beyond the falloff the box contributes exactly 0.
    if (dx >= box.soft * kDeg || dy >= box.soft * kDeg) return 0.0;
    const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
    const double dist = std::sqrt(ox * ox + oy * oy) + std::min(std::max(dx, dy), 0.0);
    return 1.0 - smoothstep(-box.soft * kDeg, box.soft * kDeg, dist);
}

// Gradient: dark floor, brighter band at the horizon, a dim neutral ceiling.
std::array<double, 3> gradient(double el) {
    const double up = 0.5 * (1.0 + std::sin(el));
    const double r = 0.02 + 0.10 * up + 0.25 * std::exp(-std::pow(el / (12 * kDeg), 2));
    return {r, r, r * 1.05};
}

// 0.27 degree radius disc toward (az 20, el 45), with a 0.05 degree soft edge.
double sun_disc(const Vec3& d) {
    const Vec3 s = equirect_direction(float(0.5 + 20.0 / 360.0), float(0.25));
    const double c = std::clamp(double(d[0]) * s[0] + double(d[1]) * s[1] + double(d[2]) * s[2], -1.0, 1.0);
    if (c < std::cos(0.30 * kDeg)) return 0.0;
    return 1.0 - smoothstep(0.25 * kDeg, 0.30 * kDeg, std::acos(c));
}

void add_sun(const Vec3& d, std::array<double, 3>& rgb) {
    const double sun = sun_disc(d);
    rgb[0] += 5.2e4 * sun, rgb[1] += 5.0e4 * sun, rgb[2] += 4.6e4 * sun;
}

}  // namespace

Vec3 studio_radiance(const Vec3& d, const StudioOptions& options) {
    const double el = std::asin(std::clamp(double(d[1]), -1.0, 1.0));
    const double az = std::atan2(double(d[0]), double(-d[2]));
    std::array<double, 3> rgb = gradient(el);
    for (const SoftBox& box : kBoxes) {
        const double v = box_value(box, box_dx(box, az), box_dy(box, el));
        rgb[0] += box.r * v, rgb[1] += box.g * v, rgb[2] += box.b * v;
    }
    if (options.sun) add_sun(d, rgb);
    return {float(rgb[0]), float(rgb[1]), float(rgb[2])};
}

Image render_studio(std::uint32_t height, const StudioOptions& options) {
    const std::uint32_t width = 2 * height;
    Image image(width, height);
    // 2 x 2 samples per texel at (x + 1/4 + i/2, y + 1/4 + j/2): azimuth and elevation of each
    // sample column and row (u = 0.5 + az / 2 pi, v = (pi/2 - el) / pi, projection.h), and the
    // boxes' distances along each.
    std::vector<double> col_az(2 * std::size_t(width)), row_el(2 * std::size_t(height));
    std::vector<double> col_sin(col_az.size()), col_cos(col_az.size());
    std::vector<double> col_dx(col_az.size() * kBoxCount), row_dy(row_el.size() * kBoxCount);
    for (std::size_t c = 0; c < col_az.size(); ++c) {
        const double u = (double(c / 2) + 0.25 + 0.5 * double(c % 2)) / width;
        col_az[c] = (u - 0.5) * 2.0 * std::numbers::pi;
        col_sin[c] = std::sin(col_az[c]), col_cos[c] = std::cos(col_az[c]);
        for (std::size_t k = 0; k < kBoxCount; ++k) col_dx[c * kBoxCount + k] = box_dx(kBoxes[k], col_az[c]);
    }
    for (std::size_t r = 0; r < row_el.size(); ++r) {
        const double v = (double(r / 2) + 0.25 + 0.5 * double(r % 2)) / height;
        row_el[r] = 0.5 * std::numbers::pi - v * std::numbers::pi;
        for (std::size_t k = 0; k < kBoxCount; ++k) row_dy[r * kBoxCount + k] = box_dy(kBoxes[k], row_el[r]);
    }
    tbb::parallel_for(0u, height, [&](std::uint32_t y) {
        std::array<std::array<double, 3>, 2> grad = {gradient(row_el[2 * y]), gradient(row_el[2 * y + 1])};
        // The boxes this row can see (box_value is exactly 0 where dy >= soft, and adding 0 changes
        // nothing): most rows see one or two of the five.
        std::array<std::size_t, kBoxCount> seen{};
        std::size_t seen_count = 0;
        for (std::size_t k = 0; k < kBoxCount; ++k)
            if (std::min(row_dy[2 * y * kBoxCount + k], row_dy[(2 * y + 1) * kBoxCount + k]) < kBoxes[k].soft * kDeg)
                seen[seen_count++] = k;
        for (std::uint32_t x = 0; x < width; ++x) {
            double acc[3] = {0, 0, 0};
            for (std::uint32_t j = 0; j < 2; ++j)
                for (std::uint32_t i = 0; i < 2; ++i) {
                    const std::size_t c = 2 * std::size_t(x) + i, r = 2 * std::size_t(y) + j;
                    std::array<double, 3> rgb = grad[j];
                    for (std::size_t b = 0; b < seen_count; ++b) {
                        const std::size_t k = seen[b];
                        const double v = box_value(kBoxes[k], col_dx[c * kBoxCount + k], row_dy[r * kBoxCount + k]);
                        rgb[0] += kBoxes[k].r * v, rgb[1] += kBoxes[k].g * v, rgb[2] += kBoxes[k].b * v;
                    }
                    if (options.sun) {
                        const double st = std::cos(row_el[r]);
                        const Vec3 d = {float(st * col_sin[c]), float(std::sin(row_el[r])), float(-st * col_cos[c])};
                        add_sun(d, rgb);
                    }
                    for (int k = 0; k < 3; ++k) acc[k] += rgb[std::size_t(k)];
                }
            for (int c = 0; c < 3; ++c)
                image.rgb[(std::size_t(y) * width + x) * 3 + std::size_t(c)] = float(acc[c] * 0.25);
        }
    });
    return image;
}

}  // namespace verve::ibl
