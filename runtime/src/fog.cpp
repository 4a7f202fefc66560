#include "verve/runtime/fog.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "parse_numbers.h"

namespace verve::runtime {

namespace {

Error bad_fog(std::string_view text, const std::string& why) {
    return detail::bad_option("--fog", text, why);
}

}  // namespace

Result<Fog> parse_fog(std::string_view text) {
    Fog fog;
    if (text == "none") return fog;
    const std::size_t comma = text.find(',');
    if (comma == std::string_view::npos) return bad_fog(text, "expected MODE,R,G,B,NEAR,FAR,DENSITY or none");
    const std::string_view mode = text.substr(0, comma);
    if (mode == "none" || mode == "0")
        fog.mode = FogMode::None;
    else if (mode == "linear" || mode == "1")
        fog.mode = FogMode::Linear;
    else if (mode == "exp" || mode == "2")
        fog.mode = FogMode::Exp;
    else if (mode == "exp2" || mode == "3")
        fog.mode = FogMode::Exp2;
    else
        return bad_fog(text, "unknown mode '" + std::string(mode) + "' (none, linear, exp, exp2 or 0..3)");
    const auto v = detail::split_floats(text.substr(comma + 1));
    if (!v || v->size() != 6) return bad_fog(text, "expected MODE then six finite numbers R,G,B,NEAR,FAR,DENSITY");
    const std::vector<float>& f = *v;
    if (f[0] < 0 || f[1] < 0 || f[2] < 0) return bad_fog(text, "the colour must be non-negative");
    fog.color = {f[0], f[1], f[2]};
    fog.near = f[3];
    fog.far = f[4];
    fog.density = f[5];
    if (fog.mode == FogMode::Linear && !(fog.near >= 0 && fog.far > fog.near))
        return bad_fog(text, "linear fog needs 0 <= NEAR < FAR");
    if ((fog.mode == FogMode::Exp || fog.mode == FogMode::Exp2) && fog.density < 0)
        return bad_fog(text, "DENSITY must be >= 0");
    return fog;
}

float fog_fraction(const Fog& fog, float d) {
    switch (fog.mode) {
        case FogMode::None: return 0;
        case FogMode::Linear: return std::clamp((d - fog.near) / (fog.far - fog.near), 0.0f, 1.0f);
        case FogMode::Exp: return 1 - std::exp(-fog.density * d);
        case FogMode::Exp2: return 1 - std::exp(-(fog.density * d) * (fog.density * d));
    }
    return 0;
}

}  // namespace verve::runtime
