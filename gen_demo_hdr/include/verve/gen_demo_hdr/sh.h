// Diffuse irradiance as 9 real spherical-harmonic coefficients per channel, windowed so that the
// reconstruction is never negative.
//
// References:
//   R. Ramamoorthi, P. Hanrahan, "An Efficient Representation for Irradiance Environment Maps",
//     SIGGRAPH 2001: the basis constants (eq. 3) and the clamped-cosine convolution
//     E_lm = A_l L_lm with A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4 (eq. 8).
//   P.-P. Sloan, "Stupid Spherical Harmonics (SH) Tricks", GDC 2008, section "Windowing": ringing
//     of a truncated SH expansion is reduced by scaling band l by a window w_l (Hann here).
//
// Convention (venv ShConvention::LambertRadiance): coefficient i, in the order
// (0,0) (1,-1) (1,0) (1,1) (2,-2) (2,-1) (2,0) (2,1) (2,2), holds w_l A_l / pi * L_lm, so the
// outgoing radiance of a white Lambertian surface with normal n is sum_i sh[i] * Y_i(n).
#pragma once

#include <array>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl {

using ShCoeffs = std::array<std::array<float, 3>, 9>;

// The 9 real SH basis functions at unit direction d (Ramamoorthi & Hanrahan eq. 3).
std::array<float, 9> sh_basis(const Vec3& d);

// L_lm = sum over texels of L * Y_lm * solid angle (double accumulation, fixed order).
std::array<std::array<double, 3>, 9> sh_project(const CubeMap& radiance);

// The Hann window of width W as a function of its band-2 strength s in [0, 1]:
// w_l = (1 + cos(pi l / W)) / 2 with sin^2(pi / W) = s, so s = 1 - w_2. s = 0 is no window
// (W = infinity); s = 1 is W = 2, i.e. w = (1, 1/2, 0), whose kernel (1 + cos)/4 is non-negative,
// so the windowed reconstruction of a non-negative radiance is non-negative.
std::array<double, 3> sh_window_weights(double strength);

// The LambertRadiance coefficients of `projected` with the window of `strength` applied.
ShCoeffs sh_lambert(const std::array<std::array<double, 3>, 9>& projected, double strength);

// sum_i sh[i] Y_i(d) for one channel.
float sh_eval(const ShCoeffs& sh, const Vec3& d, int channel);

// The smallest window strength (to 1e-4) for which the reconstruction is >= 0 in every channel
// at every texel centre of a 32^2 cube (dense enough for a degree-2 polynomial on the sphere),
// with the result: strength 0 when the unwindowed expansion is already non-negative.
struct WindowedSh {
    ShCoeffs sh;
    float strength;
};
WindowedSh sh_irradiance(const CubeMap& radiance);

}  // namespace verve::ibl
