#include "verve/runtime/lights.h"

#include <string>

#include "parse_numbers.h"

namespace verve::runtime {

namespace {

Error bad_light(std::string_view text, const std::string& why) {
    return detail::bad_option("--light", text, why);
}

}  // namespace

Result<Light> parse_light(std::string_view text) {
    const std::size_t colon = text.find(':');
    if (colon == std::string_view::npos) return bad_light(text, "expected KIND:values (dir, point, spot or rect)");
    const std::string_view kind = text.substr(0, colon);
    std::string_view rest = text.substr(colon + 1);
    Light light;
    // `,shadow` ends the values (before the colour) or the whole text (after it).
    constexpr std::string_view kShadow = ",shadow";
    if (rest.ends_with(kShadow)) {
        light.casts_shadow = true;
        rest.remove_suffix(kShadow.size());
    }
    if (const std::size_t at = rest.find('@'); at != std::string_view::npos) {
        const auto c = detail::split_floats(rest.substr(at + 1));
        if (!c || c->size() != 3 || (*c)[0] < 0 || (*c)[1] < 0 || (*c)[2] < 0)
            return bad_light(text, "colour must be @R,G,B with three non-negative numbers");
        light.color = {(*c)[0], (*c)[1], (*c)[2]};
        rest = rest.substr(0, at);
    }
    if (!light.casts_shadow && rest.ends_with(kShadow)) {
        light.casts_shadow = true;
        rest.remove_suffix(kShadow.size());
    }
    const auto v = detail::split_floats(rest);
    if (!v) return bad_light(text, "values must be finite numbers separated by commas");
    const std::vector<float>& f = *v;
    auto vec = [&](std::size_t i) { return Vec3{f[i], f[i + 1], f[i + 2]}; };
    if (kind == "dir") {
        if (f.size() != 4) return bad_light(text, "dir takes DX,DY,DZ,I");
        light.kind = LightKind::Directional;
        light.direction = vec(0);
        light.intensity = f[3];
    } else if (kind == "point") {
        if (f.size() != 4 && f.size() != 5) return bad_light(text, "point takes X,Y,Z,I[,RANGE]");
        light.kind = LightKind::Point;
        light.position = vec(0);
        light.intensity = f[3];
        if (f.size() == 5) light.range = f[4];
    } else if (kind == "spot") {
        if (f.size() != 9 && f.size() != 10)
            return bad_light(text, "spot takes X,Y,Z,DX,DY,DZ,I,INNER_DEG,OUTER_DEG[,RANGE]");
        light.kind = LightKind::Spot;
        light.position = vec(0);
        light.direction = vec(3);
        light.intensity = f[6];
        light.inner_deg = f[7];
        light.outer_deg = f[8];
        if (f.size() == 10) light.range = f[9];
        if (!(light.inner_deg >= 0 && light.inner_deg <= light.outer_deg && light.outer_deg < 90))
            return bad_light(text, "cone angles must satisfy 0 <= INNER_DEG <= OUTER_DEG < 90");
    } else if (kind == "rect") {
        if (f.size() != 10) return bad_light(text, "rect takes X,Y,Z,EXX,EXY,EXZ,EYX,EYY,EYZ,I");
        light.kind = LightKind::Rect;
        light.position = vec(0);
        light.ex = vec(3);
        light.ey = vec(6);
        light.intensity = f[9];
        if (length(cross(light.ex, light.ey)) <= 0) return bad_light(text, "the half edges EX and EY span no area");
    } else {
        return bad_light(text, "unknown light kind '" + std::string(kind) + "' (dir, point, spot or rect)");
    }
    if (light.intensity < 0) return bad_light(text, "intensity must be >= 0");
    if (light.range < 0) return bad_light(text, "range must be >= 0");
    if ((light.kind == LightKind::Directional || light.kind == LightKind::Spot) && length(light.direction) <= 0)
        return bad_light(text, "direction must not be zero");
    light.direction = normalize(light.direction);
    return light;
}

std::vector<Light> default_lights() {
    Light key;
    key.kind = LightKind::Directional;
    key.direction = normalize(Vec3{0.4f, -1.0f, -0.5f});
    key.intensity = 2.5f;
    key.casts_shadow = true;
    return {key};
}

std::vector<bool> shadow_casters(const std::vector<Light>& lights) {
    std::vector<bool> casts(lights.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < lights.size(); ++i) any = any || lights[i].casts_shadow;
    bool dir = false, spot = false;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        if (any) {
            casts[i] = l.casts_shadow;
        } else if (l.kind == LightKind::Directional && !dir) {
            casts[i] = dir = true;
        } else if (l.kind == LightKind::Spot && !spot) {
            casts[i] = spot = true;
        }
    }
    return casts;
}

bool has_area_light(const std::vector<Light>& lights) {
    for (const Light& l : lights)
        if (l.kind == LightKind::Rect) return true;
    return false;
}

}  // namespace verve::runtime
