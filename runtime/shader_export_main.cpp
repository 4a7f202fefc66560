// vshader_export OUT.json: writes the GLSL ES 3.00 texts of runtime/ and the defines of every
// variant, for the web library (web/src/shaders.js), so that the C++ and the WebGL2 runtimes use
// one copy of each shader: the JavaScript prepends "#version 300 es" and the same "#define X 1"
// lines this runtime's shader_variant.cpp writes, and edits nothing else.
//
// The texts are runtime/shaders/*.glsl as the C++ build embeds them (includes resolved), taken
// from the runtime's own assembled programs: the body is what follows the version and define lines.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "verve/runtime/shader_variant.h"

namespace rt = verve::runtime;

namespace {

std::string prefix(const std::vector<std::string>& defines) {
    std::string s = "#version 300 es\n";
    for (const std::string& d : defines) s += "#define " + d + " 1\n";
    return s;
}

// The text after the version and define lines; empty when the runtime assembled it differently
// (then the exporter fails rather than hand the browser a different program).
std::string body(const std::string& source, const std::vector<std::string>& defines) {
    const std::string p = prefix(defines);
    return source.compare(0, p.size(), p) == 0 ? source.substr(p.size()) : std::string();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: vshader_export OUT.json\n";
        return 2;
    }
    nlohmann::ordered_json out;
    out["format"] = "verve-shaders/1";
    const rt::ShaderSource base = rt::pbr_shader(1, {});
    const rt::ShaderSource shadow = rt::shadow_shader(0), pick = rt::pick_shader(0),
                           distance = rt::point_distance_shader(0), prepass = rt::prepass_shader(0),
                           bg = rt::background_shader();
    out["vertex"] = body(base.vertex, base.defines);
    out["pbr_fragment"] = body(base.fragment, base.defines);
    out["shadow_fragment"] = body(shadow.fragment, shadow.defines);
    out["pick_fragment"] = body(pick.fragment, pick.defines);
    out["point_distance_fragment"] = body(distance.fragment, distance.defines);
    out["prepass_fragment"] = body(prepass.fragment, prepass.defines);
    out["background_vertex"] = body(bg.vertex, bg.defines);
    out["background_fragment"] = body(bg.fragment, bg.defines);
    // Defines per variant: "BITS/FEATURES" with FEATURES = shadow | 2 area_light | 4 point_shadow | 8 fog
    // (renderer.cpp's program key).
    nlohmann::ordered_json pbr, depth, picking, distances, prepasses;
    for (std::uint32_t bits = 0; bits < 32; ++bits) {
        for (std::uint32_t f = 0; f < 16; ++f) {
            const rt::SceneFeatures features{(f & 1) != 0, (f & 2) != 0, (f & 4) != 0, (f & 8) != 0};
            const rt::ShaderSource s = rt::pbr_shader(bits, features);
            if (body(s.vertex, s.defines) != out["vertex"] || body(s.fragment, s.defines) != out["pbr_fragment"]) {
                std::cerr << "vshader_export: variant " << bits << "/" << f << " is not the shared text plus defines\n";
                return 4;
            }
            pbr[std::to_string(bits) + "/" + std::to_string(f)] = s.defines;
        }
        depth[std::to_string(bits)] = rt::shadow_shader(bits).defines;
        picking[std::to_string(bits)] = rt::pick_shader(bits).defines;
        distances[std::to_string(bits)] = rt::point_distance_shader(bits).defines;
        prepasses[std::to_string(bits)] = rt::prepass_shader(bits).defines;
    }
    out["pbr_defines"] = pbr;
    out["shadow_defines"] = depth;
    out["pick_defines"] = picking;
    out["point_distance_defines"] = distances;
    out["prepass_defines"] = prepasses;
    for (const char* key : {"vertex", "pbr_fragment", "shadow_fragment", "pick_fragment", "point_distance_fragment",
                            "prepass_fragment", "background_vertex", "background_fragment"})
        if (out[key].get<std::string>().empty()) {
            std::cerr << "vshader_export: could not take the " << key << " text apart from its defines\n";
            return 4;
        }
    // Written beside the target and renamed: a failed run never leaves half a file.
    const std::string target = argv[1], tmp = target + ".tmp";
    {
        std::ofstream file(tmp, std::ios::binary);
        file << out.dump(1) << "\n";
        if (!file) {
            std::cerr << "vshader_export: cannot write " << tmp << "\n";
            return 3;
        }
    }
    if (std::rename(tmp.c_str(), target.c_str()) != 0) {
        std::cerr << "vshader_export: cannot rename " << tmp << " to " << target << "\n";
        return 3;
    }
    return 0;
}
