// Distance fog of a preview (the seed's `.fog(FogOpts)`, transported as data-glfog's 7 scalars):
// applied to the shaded radiance before exposure and ACES, by the radial eye-space distance d
// from the camera to the fragment.
#pragma once

#include <string_view>

#include "verve/runtime/error.h"
#include "verve/runtime/math.h"

namespace verve::runtime {

// The seed's modes, numbered as data-glfog's first scalar.
enum class FogMode { None = 0, Linear = 1, Exp = 2, Exp2 = 3 };

// The fraction f of the fog colour (color' = mix(color, fog_color, f)):
//   Linear: f = clamp((d - near) / (far - near), 0, 1)
//   Exp:    f = 1 - exp(-density * d)
//   Exp2:   f = 1 - exp(-(density * d)^2)
// Colour in linear radiance (the environment's units, so a fog matching the background blends
// seamlessly); near and far in model units (Linear only), density per model unit (Exp, Exp2).
struct Fog {
    FogMode mode = FogMode::None;
    Vec3 color{0.5f, 0.5f, 0.5f};
    float near = 0, far = 1, density = 0;
};

// vpreview's --fog: "MODE,R,G,B,NEAR,FAR,DENSITY", MODE a name (none, linear, exp, exp2) or
// data-glfog's number (0..3); or just "none". Fails with BadOption when the count is not 7, a
// value is not finite, a colour is negative, linear has far <= near or near < 0, exp/exp2 have
// density < 0.
Result<Fog> parse_fog(std::string_view text);

// The fraction of fog at distance d (the formulas above, on the CPU: the tests' reference).
float fog_fraction(const Fog& fog, float d);

}  // namespace verve::runtime
