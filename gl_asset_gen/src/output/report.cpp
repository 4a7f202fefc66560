#include "verve/gl_asset_gen/output/report.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {

namespace {

// Per stored texture: its encoding, why, and (with --report) each level's error against the raw
// baked level. PSNR is null where the level is identical (infinite PSNR).
nlohmann::ordered_json texture_reports_json(const std::vector<TextureReport>& reports) {
    auto out = nlohmann::ordered_json::array();
    for (const TextureReport& r : reports) {
        auto levels = nlohmann::ordered_json::array();
        for (const LevelError& e : r.errors) {
            nlohmann::ordered_json psnr = nullptr;
            if (std::isfinite(e.psnr)) psnr = std::round(e.psnr * 100.0) / 100.0;
            levels.push_back({{"level", e.level},
                              {"width", e.width},
                              {"height", e.height},
                              {"stored", e.stored},
                              {"bytes", e.bytes},
                              {"psnr_db", psnr},
                              {"max_error", e.max_error}});
        }
        nlohmann::ordered_json t = {{"role", r.role},          {"encoding", r.encoding}, {"quality", r.quality},
                                    {"width", r.width},        {"height", r.height},     {"levels", r.levels},
                                    {"stored_bytes", r.bytes}, {"reason", r.reason}};
        if (r.role == "normal" && r.lossy_error > 0) t["lossy_rms_degrees"] = r.lossy_error;
        if (r.role == "linear" && r.lossy_error > 0) t["lossy_psnr_db"] = r.lossy_error;
        t["level_errors"] = levels;
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace

std::string report_json(const std::string& input, const std::string& output, diag::ExitCode exit, const CompileStats& s,
                        const diag::Reporter& reporter) {
    nlohmann::ordered_json j;
    j["generator"] = kGeneratorName;
    j["version"] = kGeneratorVersion;
    j["input"] = input;
    j["output"] = output;
    j["exit_code"] = diag::to_int(exit);
    j["stats"] = {{"source_bytes", s.source_bytes},
                  {"output_bytes", s.output_bytes},
                  {"nodes", s.nodes},
                  {"submeshes", s.submeshes},
                  {"submeshes_merged", s.submeshes_merged},
                  {"materials", s.materials},
                  {"triangles_in", s.triangles_in},
                  {"triangles_out", s.triangles_out},
                  {"zero_area_triangles_dropped", s.optimize.degenerate_triangles_dropped},
                  {"vertices_out", s.vertices_out},
                  {"vertices_merged", s.optimize.vertices_merged},
                  {"tangents_generated", s.tangents_generated},
                  {"tangents_kept", s.tangents_kept},
                  {"flat_normals_generated", s.primitives.flat_normals_generated},
                  {"strips_and_fans_converted", s.primitives.strips_and_fans},
                  {"mirrored_nodes", s.mirrored_nodes},
                  {"degenerate_nodes", s.degenerate_nodes},
                  {"flattened_copies", s.flattened_copies},
                  {"uv_transforms_baked", s.uv_transforms_baked}};
    j["textures"] = {{"stored", s.textures.textures},
                     {"source_bytes", s.textures.source_bytes},
                     {"stored_bytes", s.textures.stored_bytes},
                     {"deduplicated_uses", s.textures.deduplicated},
                     {"images_left_out", s.textures.images_unused}};
    j["textures"]["per_texture"] = texture_reports_json(s.textures.reports);
    j["geometry"] = geometry_report_json(s.geometry);
    const bool coded = !s.morph.target_bits.empty();  // int16-meshopt: bits and angles per target
    auto targets = nlohmann::ordered_json::array();
    std::array<std::uint32_t, 3> min_bits{99, 99, 99}, max_bits{0, 0, 0};
    for (std::size_t t = 0; t < s.morph.table.size(); ++t) {
        targets.push_back(
            {{"name", s.morph.table[t].name},
             {"default_weight", s.morph.table[t].default_weight},
             {"max_error", s.morph.table[t].max_error},
             {"max_normal_error", t < s.morph.target_normal_error.size() ? s.morph.target_normal_error[t] : 0.0}});
        if (!coded) continue;
        targets.back()["bits"] = s.morph.target_bits[t];
        targets.back()["max_tangent_error_degrees"] = s.morph.target_tangent_error[t];
        for (std::size_t k = 0; k < 3; ++k) {
            min_bits[k] = std::min(min_bits[k], s.morph.target_bits[t][k]);
            max_bits[k] = std::max(max_bits[k], s.morph.target_bits[t][k]);
        }
    }
    j["morph"] = {{"encoding", s.morph.encoding},
                  {"width", s.morph.width},
                  {"height", s.morph.height},
                  {"submeshes", s.morph.morphed_submeshes},
                  {"max_position_error", s.morph.max_position_error},
                  {"max_normal_error", s.morph.max_normal_error}};
    if (coded) {
        // Like the geometry streams: bits [min, max] over targets of position, normal, tangent codes.
        j["morph"]["bits"] = {{"position", {min_bits[0], max_bits[0]}},
                              {"normal", {min_bits[1], max_bits[1]}},
                              {"tangent", {min_bits[2], max_bits[2]}}};
        j["morph"]["max_position_error_of_diagonal"] =
            s.morph.scene_diagonal > 0 ? s.morph.max_position_error / s.morph.scene_diagonal : 0.0;
        j["morph"]["max_normal_error_degrees"] = s.morph.max_normal_error_degrees;
        j["morph"]["max_tangent_error_degrees"] = s.morph.max_tangent_error;
    }
    j["morph"]["targets"] = targets;
    j["instancing"] = {{"instanced_nodes", s.instancing.instanced_nodes},
                       {"instances", s.instancing.instances},
                       {"mirrored_instances", s.instancing.mirrored_instances},
                       {"gpu_instancing_nodes", s.instancing.gpu_instancing_nodes}};
    auto diags = nlohmann::ordered_json::array();
    auto unsupported = nlohmann::ordered_json::array();
    std::size_t tolerated = 0;
    for (const auto& d : reporter.diagnostics()) {
        diags.push_back({{"code", d.code},
                         {"severity", std::string(diag::severity_name(d.severity))},
                         {"pointer", d.pointer},
                         {"message", d.message}});
        // A validator Error compiled past (validate.h, tolerance_reason): flagged, so CI can count them.
        if (d.severity == diag::Severity::Warning && d.message.find(kToleratedMarker) != std::string::npos) {
            diags.back()["tolerated_error"] = true;
            ++tolerated;
        }
        if (d.code == "UNSUPPORTED_EXTENSION") unsupported.push_back(d.message.substr(0, d.message.find(' ')));
    }
    j["diagnostics"] = diags;
    j["tolerated_errors"] = tolerated;
    j["unsupported_extensions"] = unsupported;
    return j.dump(2) + "\n";
}

}  // namespace verve::gl_asset_gen
