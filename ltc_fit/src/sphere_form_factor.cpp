// The horizon-clipped sphere form factor; see sphere_form_factor.h.
#include "verve/ltc_fit/sphere_form_factor.h"

#include <algorithm>
#include <cmath>

#include "verve/ltc_fit/vec3.h"

namespace verve::ltc_fit {

double sphere_form_factor_ratio(double z, double len) {
    z = std::clamp(z, -1.0, 1.0);
    if (len <= 0) return std::max(z, 0.0);
    len = std::min(len, 1.0);
    const double sigma = std::asin(std::sqrt(len));  // the cap's half-angle
    const double ct = z, st = std::sqrt(std::max(0.0, 1.0 - z * z));
    // In polar coordinates (rho, phi) about the cap's centre, w.z = A + B cos(phi) with
    // A = cos(theta_c) cos(rho), B = sin(theta_c) sin(rho) >= 0, and
    //   integral over phi in [0, 2pi) of max(0, A + B cos phi) =
    //     2 pi A                         if A >= B,
    //     0                              if A <= -B,
    //     2 (A phi0 + B sin phi0)        otherwise, phi0 = acos(-A / B).
    constexpr int kSteps = 512;
    const double h = sigma / kSteps;
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
        const double rho = (i + 0.5) * h;
        const double a = ct * std::cos(rho), b = st * std::sin(rho);
        double inner;
        if (a >= b) {
            inner = 2.0 * kPi * a;
        } else if (a <= -b) {
            inner = 0;
        } else {
            const double phi0 = std::acos(std::clamp(-a / b, -1.0, 1.0));
            inner = 2.0 * (a * phi0 + b * std::sin(phi0));
        }
        sum += inner * std::sin(rho);
    }
    const double ff = sum * h / kPi;
    return std::clamp(ff / len, 0.0, 1.0);
}

}  // namespace verve::ltc_fit
