// The --report JSON (see report.h).
#include "verve/gen_demo_hdr/report.h"

#include <nlohmann/json.hpp>

namespace verve::ibl {

std::string report_json(const Report& r) {
    nlohmann::ordered_json j;
    j["input"] = r.input;
    j["layout"] = r.layout;
    j["colorspace"] = r.colorspace;
    j["width"] = r.width;
    j["height"] = r.height;
    j["source_face_size"] = r.source_face_size;
    j["fast"] = r.fast;
    j["sanitized"] = {{"nan", r.sanitized.nan}, {"inf", r.sanitized.inf}, {"negative", r.sanitized.negative}};
    j["clamped"] = r.clamped;
    j["range_compressed"] = r.range_compressed;
    j["source_energy"] = r.source_energy;
    j["resample_energy_error"] = r.resample_energy_error;
    j["sh_window"] = r.sh_window;
    j["radiance_scale"] = r.radiance_scale;
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (const LevelReport& l : r.levels) {
        nlohmann::ordered_json e;
        e["size"] = l.size;
        e["roughness"] = l.roughness;
        e["method"] = std::string(method_name(l.method));
        e["samples"] = l.samples;
        e["brute_source"] = l.brute_source;
        e["seconds"] = l.seconds;
        e["cpu_seconds"] = l.cpu_seconds;
        e["energy_error"] = l.energy_error;
        e["half_overflow"] = l.half_overflow;
        if (l.has_error) {
            e["rel_rmse"] = l.rel_rmse;
            e["p999_stops"] = l.p999_stops;
            e["texels_compared"] = l.texels_compared;
            e["reference_source_size"] = l.reference_source_size;
            e["reference_seconds"] = l.reference_seconds;
        }
        levels.push_back(e);
    }
    j["levels"] = levels;
    nlohmann::ordered_json stages = nlohmann::ordered_json::object();
    for (const Stage& s : r.stages) stages[s.name] = {{"seconds", s.seconds}, {"cpu_seconds", s.cpu_seconds}};
    j["stages"] = stages;
    j["total_seconds"] = r.total_seconds;
    j["total_cpu_seconds"] = r.total_cpu_seconds;
    return j.dump(2) + "\n";
}

}  // namespace verve::ibl
