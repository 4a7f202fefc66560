// The procedural studio environment (see procedural.h).
#include "verve/gen_demo_hdr/procedural.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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

// A rounded-rectangle soft box centred at (az0, el0) with half extents (hw, hh) in radians and a
// falloff of `soft` radians: 1 inside, 0 outside.
double soft_box(double az, double el, double az0, double el0, double hw, double hh, double soft) {
    const double dx = std::fabs(delta_azimuth(az, az0)) * std::cos(el0) - hw;
    const double dy = std::fabs(el - el0) - hh;
    const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
    const double dist = std::sqrt(ox * ox + oy * oy) + std::min(std::max(dx, dy), 0.0);
    return 1.0 - smoothstep(-soft, soft, dist);
}

}  // namespace

Vec3 studio_radiance(const Vec3& d, const StudioOptions& options) {
    const double el = std::asin(std::clamp(double(d[1]), -1.0, 1.0));
    const double az = std::atan2(double(d[0]), double(-d[2]));
    // Gradient: dark floor, brighter band at the horizon, a dim neutral ceiling.
    const double up = 0.5 * (1.0 + std::sin(el));
    double r = 0.02 + 0.10 * up + 0.25 * std::exp(-std::pow(el / (12 * kDeg), 2));
    double g = r;
    double b = r * 1.05;
    // Key: a large warm soft box up-left in front.
    const double key = soft_box(az, el, -40 * kDeg, 35 * kDeg, 18 * kDeg, 12 * kDeg, 3 * kDeg);
    r += 8.0 * key, g += 7.2 * key, b += 6.0 * key;
    // Fill: a cooler, dimmer box right.
    const double fill = soft_box(az, el, 65 * kDeg, 15 * kDeg, 14 * kDeg, 20 * kDeg, 5 * kDeg);
    r += 1.6 * fill, g += 1.8 * fill, b += 2.2 * fill;
    // Rims: two tall thin strips behind.
    for (const double az0 : {150 * kDeg, -150 * kDeg}) {
        const double rim = soft_box(az, el, az0, 20 * kDeg, 2.5 * kDeg, 30 * kDeg, 1 * kDeg);
        r += 5.0 * rim, g += 5.0 * rim, b += 5.0 * rim;
    }
    // A white overhead panel.
    const double top = soft_box(az, el, 0.0, 80 * kDeg, 40 * kDeg, 6 * kDeg, 2 * kDeg);
    r += 2.0 * top, g += 2.0 * top, b += 2.0 * top;
    if (options.sun) {
        // 0.27 degree radius disc toward (az 20, el 45), with a 0.05 degree soft edge.
        const Vec3 s = equirect_direction(float(0.5 + 20.0 / 360.0), float(0.25));
        const double c =
            std::clamp(double(d[0]) * s[0] + double(d[1]) * s[1] + double(d[2]) * s[2], -1.0, 1.0);
        const double ang = std::acos(c);
        const double sun = 1.0 - smoothstep(0.25 * kDeg, 0.30 * kDeg, ang);
        r += 5.2e4 * sun, g += 5.0e4 * sun, b += 4.6e4 * sun;
    }
    return {float(r), float(g), float(b)};
}

Image render_studio(std::uint32_t height, const StudioOptions& options) {
    const std::uint32_t width = 2 * height;
    Image image(width, height);
    tbb::parallel_for(0u, height, [&](std::uint32_t y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            double acc[3] = {0, 0, 0};
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) {
                    const float u = (float(x) + 0.25f + 0.5f * float(i)) / float(width);
                    const float v = (float(y) + 0.25f + 0.5f * float(j)) / float(height);
                    const Vec3 l = studio_radiance(equirect_direction(u, v), options);
                    for (int c = 0; c < 3; ++c) acc[c] += l[std::size_t(c)];
                }
            for (int c = 0; c < 3; ++c)
                image.rgb[(std::size_t(y) * width + x) * 3 + std::size_t(c)] = float(acc[c] * 0.25);
        }
    });
    return image;
}

}  // namespace verve::ibl
