// The horizon-clipped form factor of a sphere, the third channel of the second table. A shader
// can approximate the horizon clipping of a polygon by that of the sphere with the polygon's
// vector form factor (the approach of the LTC authors' later material), instead of clipping the
// polygon itself. The integral is the classic cosine-weighted integral over a spherical cap cut
// by a great circle.
//
// A sphere seen under the half-angle s, centred at the direction of elevation cosine z (the
// z of the normalised vector form factor F), has the unclipped vector form factor length
// |F| = sin^2 s. Its form factor clipped to the upper hemisphere is
//   FF(z, |F|) = (1/pi) * integral over the cap and z > 0 of w.z dw.
// The channel stores FF / |F| (in [0, 1]; the shader multiplies it by |F|), on the node grid
// x = z * 0.5 + 0.5 = a / (N-1), y = |F| = t / (N-1): not the roughness and view-angle axes of
// the other channels.
#pragma once

namespace verve::ltc_fit {

// FF(z, len) / len for z in [-1, 1], len in (0, 1]; at len = 0 the limit max(z, 0).
// Evaluated by integrating over the cap's polar angle (a 512-point midpoint rule) with
// the azimuthal integral in closed form; accurate to about 1e-6.
double sphere_form_factor_ratio(double z, double len);

}  // namespace verve::ltc_fit
