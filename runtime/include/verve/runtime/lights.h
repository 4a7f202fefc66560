// Direct lights of a preview and the text syntax of vpreview's --light.
#pragma once

#include <string_view>
#include <vector>

#include "verve/runtime/error.h"
#include "verve/runtime/math.h"

namespace verve::runtime {

enum class LightKind { Directional, Point, Spot, Rect };

// Units: intensity is radiance-scale (directional: irradiance at normal incidence; point and
// spot: intensity, divided by distance squared; rect: emitted radiance). Colours are linear.
struct Light {
    LightKind kind = LightKind::Directional;
    Vec3 color{1, 1, 1};
    float intensity = 1;
    Vec3 position{};                       // point, spot, rect (centre)
    Vec3 direction{0, -1, 0};              // directional and spot: the direction light travels
    float range = 0;                       // point, spot: 0 = no cut-off
    float inner_deg = 20, outer_deg = 30;  // spot cone half angles
    Vec3 ex{0.5f, 0, 0}, ey{0, 0.5f, 0};   // rect half-edge vectors; emits towards cross(ex, ey)
    bool casts_shadow = false;             // `,shadow` on the command line (see shadow_casters)
};

// Parses one --light value:
//   dir:DX,DY,DZ,I[,shadow]           directional light travelling along D
//   point:X,Y,Z,I[,RANGE][,shadow]
//   spot:X,Y,Z,DX,DY,DZ,I,INNER_DEG,OUTER_DEG[,RANGE][,shadow]
//   rect:X,Y,Z,EXX,EXY,EXZ,EYX,EYY,EYZ,I[,shadow]   single-sided rect, corners P +- EX +- EY
// each optionally followed by @R,G,B (linear colour); `,shadow` may also come after the colour.
// Fails with BadOption on anything else (wrong count, non-finite numbers, zero direction,
// inner > outer, zero-area rect).
Result<Light> parse_light(std::string_view text);

// The lights used when none is given: a key light from the upper left casting the shadow.
std::vector<Light> default_lights();

// Which lights cast (true per entry of `lights`): the ones marked casts_shadow; when none is
// marked, the previous default: the first directional and the first spot light.
std::vector<bool> shadow_casters(const std::vector<Light>& lights);

bool has_area_light(const std::vector<Light>& lights);

}  // namespace verve::runtime
