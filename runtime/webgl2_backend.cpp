#include "webgl2_backend.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

extern char** environ;

namespace verve::vpreview {

namespace {

namespace rt = verve::runtime;
using nlohmann::ordered_json;

ordered_json vec(const rt::Vec3& v) {
    return ordered_json::array({v.x, v.y, v.z});
}

const char* kind_name(rt::LightKind k) {
    switch (k) {
        case rt::LightKind::Directional: return "directional";
        case rt::LightKind::Point: return "point";
        case rt::LightKind::Spot: return "spot";
        case rt::LightKind::Rect: return "rect";
    }
    return "directional";
}

std::string env_or(const char* name, const char* fallback) {
    const char* v = std::getenv(name);
    return v && *v ? v : fallback;
}

// The options as web/src/frame.js's resolveFrame takes them, plus the files and outputs.
ordered_json to_json(const rt::PreviewOptions& o) {
    ordered_json j;
    // Paths absolute for the server; the names as given for the diagnostics (as the EGL backend's).
    j["model"] = std::filesystem::absolute(o.model).string();
    j["modelName"] = o.model.string();
    j["envName"] = o.environment ? ordered_json(o.environment->string()) : ordered_json();
    j["ltcName"] = o.ltc ? ordered_json(o.ltc->string()) : ordered_json();
    j["env"] = o.environment ? ordered_json(std::filesystem::absolute(*o.environment).string()) : ordered_json();
    j["ltc"] = o.ltc ? ordered_json(std::filesystem::absolute(*o.ltc).string()) : ordered_json();
    j["output"] = o.output.empty() ? ordered_json() : ordered_json(std::filesystem::absolute(o.output).string());
    j["width"] = o.width;
    j["height"] = o.height;
    j["camera"] = o.camera ? ordered_json{{"yawDeg", o.camera->yaw_deg},
                                          {"pitchDeg", o.camera->pitch_deg},
                                          {"distance", o.camera->distance}}
                           : ordered_json();
    if (o.lights) {
        j["lights"] = ordered_json::array();
        for (const rt::Light& l : *o.lights)
            j["lights"].push_back({{"kind", kind_name(l.kind)},
                                   {"color", vec(l.color)},
                                   {"intensity", l.intensity},
                                   {"position", vec(l.position)},
                                   {"direction", vec(l.direction)},
                                   {"range", l.range},
                                   {"innerDeg", l.inner_deg},
                                   {"outerDeg", l.outer_deg},
                                   {"ex", vec(l.ex)},
                                   {"ey", vec(l.ey)},
                                   {"castsShadow", l.casts_shadow}});
    } else {
        j["lights"] = nullptr;
    }
    j["morphWeights"] = o.morph_weights;
    j["namedMorphWeights"] = ordered_json::array();
    for (const auto& [name, w] : o.named_morph_weights) j["namedMorphWeights"].push_back({name, w});
    // --fog: mode 1 linear, 2 exp, 3 exp2 (fog.h); null: none.
    j["fog"] = o.fog.mode == rt::FogMode::None ? ordered_json()
                                               : ordered_json{{"mode", static_cast<int>(o.fog.mode)},
                                                              {"color", vec(o.fog.color)},
                                                              {"near", o.fog.near},
                                                              {"far", o.fog.far},
                                                              {"density", o.fog.density}};
    // --debug: the depth + normal prepass instead of the shaded frame.
    j["debug"] = o.debug == rt::DebugView::Depth ? "depth" : o.debug == rt::DebugView::Normals ? "normals" : "none";
    j["turntable"] = o.turntable;
    j["printStream"] = o.print_stream;
    j["pick"] = o.pick ? ordered_json::array({o.pick->first, o.pick->second}) : ordered_json();
    j["shaders"] = env_or("VERVE_WEB_SHADERS", VERVE_WEB_SHADERS);
    return j;
}

}  // namespace

rt::Result<int> run_webgl2_preview(const rt::PreviewOptions& options) {
    if (auto refused = rt::check_contact_sheet(options)) return *refused;
    const std::string web = env_or("VERVE_WEB_DIR", VERVE_WEB_DIR);
    const std::string node = env_or("VERVE_NODE", "node");
    const std::string driver = web + "/tools/vpreview_webgl2.mjs";
    if (!std::filesystem::exists(driver))
        return rt::make_error("BackendUnavailable", "the WebGL2 backend's driver " + driver + " does not exist",
                              diag::ExitCode::Internal);
    std::string config = (std::filesystem::temp_directory_path() / "vpreview-webgl2-XXXXXX").string();
    const int fd = mkstemp(config.data());
    if (fd < 0)
        return rt::make_error("IoError", "cannot create a temporary file for the browser backend", diag::ExitCode::Io);
    close(fd);
    {
        std::ofstream out(config);
        out << to_json(options).dump();
        if (!out) return rt::make_error("IoError", "cannot write " + config, diag::ExitCode::Io);
    }
    std::vector<std::string> args{node, driver, config};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, node.c_str(), nullptr, nullptr, argv.data(), environ);
    int status = 0;
    if (spawned == 0) waitpid(pid, &status, 0);
    std::filesystem::remove(config);
    if (spawned != 0)
        return rt::make_error("BackendUnavailable", "cannot run '" + node + "' (install Node.js 20 or set VERVE_NODE)",
                              diag::ExitCode::Internal);
    if (!WIFEXITED(status))
        return rt::make_error("BackendUnavailable", "the browser driver was killed", diag::ExitCode::Internal);
    return WEXITSTATUS(status);
}

}  // namespace verve::vpreview
