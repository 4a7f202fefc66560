// The validator's report (validation_report.h): validate/'s passes in order, the decoded-data pass
// for compressed assets, aggregation and glTF-Validator's JSON.
#include "verve/gl_asset_gen/output/validation_report.h"

#include <algorithm>
#include <map>

#include "validate/validate_internal.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace {

using validation::json;

std::string info_json(const json& root) {
    json info = json::object();
    if (!root.is_object()) return info.dump(-1, ' ', false, json::error_handler_t::replace);
    const auto asset = root.find("asset");
    if (asset != root.end() && asset->is_object()) {
        if (asset->contains("version") && (*asset)["version"].is_string()) info["version"] = (*asset)["version"];
        if (asset->contains("generator") && (*asset)["generator"].is_string())
            info["generator"] = (*asset)["generator"];
    }
    for (const char* k : {"extensionsUsed", "extensionsRequired"}) {
        if (root.contains(k) && root[k].is_array()) info[k] = root[k];
    }
    auto count = [&](const char* k) { return validation::collection_size(root, k); };
    info["animationCount"] = count("animations");
    info["materialCount"] = count("materials");
    bool morph = false;
    std::size_t draws = 0, max_uvs = 0, max_influences = 0, max_attributes = 0;
    std::uint64_t vertices = 0, triangles = 0;
    if (root.contains("meshes") && root["meshes"].is_array()) {
        for (const auto& mesh : root["meshes"]) {
            if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
            for (const auto& prim : mesh["primitives"]) {
                if (!prim.is_object()) continue;
                ++draws;
                morph = morph || (prim.contains("targets") && prim["targets"].is_array() && !prim["targets"].empty());
                if (!prim.contains("attributes") || !prim["attributes"].is_object()) continue;
                const json& attrs = prim["attributes"];
                std::size_t uvs = 0, joints = 0;
                for (auto it = attrs.begin(); it != attrs.end(); ++it) {
                    uvs += it.key().rfind("TEXCOORD_", 0) == 0;
                    joints += it.key().rfind("JOINTS_", 0) == 0;
                }
                max_uvs = std::max(max_uvs, uvs);
                max_influences = std::max(max_influences, joints * 4);
                max_attributes = std::max(max_attributes, attrs.size());
                std::uint64_t n = 0;
                if (attrs.contains("POSITION")) {
                    if (const auto i = validation::as_index(attrs["POSITION"])) {
                        if (const json* a = validation::element(root, "accessors", *i))
                            n = validation::get_or(*a, "count", std::uint64_t{0});
                    }
                }
                vertices += n;
                std::uint64_t elements = n;
                if (prim.contains("indices")) {
                    if (const auto i = validation::as_index(prim["indices"])) {
                        if (const json* a = validation::element(root, "accessors", *i))
                            elements = validation::get_or(*a, "count", std::uint64_t{0});
                    }
                }
                const long mode = validation::get_or(prim, "mode", 4L);
                if (mode == 4)
                    triangles += elements / 3;
                else if ((mode == 5 || mode == 6) && elements >= 3)
                    triangles += elements - 2;
            }
        }
    }
    info["hasMorphTargets"] = morph;
    info["hasSkins"] = count("skins") > 0;
    info["hasTextures"] = count("textures") > 0;
    info["hasDefaultScene"] = root.contains("scene");
    info["drawCallCount"] = draws;
    info["totalVertexCount"] = vertices;
    info["totalTriangleCount"] = triangles;
    info["maxUVs"] = max_uvs;
    info["maxInfluences"] = max_influences;
    info["maxAttributes"] = max_attributes;
    return info.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Many issues of one code: the first kKeep as they are, then one summary carrying the count and
// the first pointers of the rest.
constexpr std::size_t kKeep = 10;
constexpr std::size_t kPointersShown = 5;

std::vector<ReportedIssue> aggregate(const std::vector<diag::Diagnostic>& all) {
    std::vector<ReportedIssue> out;
    std::map<std::string, std::size_t> seen;
    std::map<std::string, std::size_t> summary;  // code -> index in out
    for (const auto& d : all) {
        const std::size_t n = seen[d.code]++;
        if (n < kKeep) {
            out.push_back({d, 1, {}});
            continue;
        }
        auto it = summary.find(d.code);
        if (it == summary.end()) {
            ReportedIssue s{d, 0, {}};
            it = summary.emplace(d.code, out.size()).first;
            out.push_back(std::move(s));
        }
        ReportedIssue& s = out[it->second];
        ++s.count;
        if (s.more_pointers.size() < kPointersShown) {
            s.more_pointers.push_back(d.pointer.empty() && d.offset ? "byte " + std::to_string(*d.offset) : d.pointer);
        }
    }
    for (auto& r : out) {
        if (r.count > 1) {
            std::string list;
            for (const auto& p : r.more_pointers) list += (list.empty() ? "" : ", ") + p;
            r.diagnostic.message = std::to_string(r.count) + " more issues like the " + std::to_string(kKeep) +
                                   " above (first at " + list + (r.count > r.more_pointers.size() ? ", ..." : "") +
                                   "); the first of them: " + r.diagnostic.message;
        }
    }
    return out;
}

}  // namespace

ValidationReport validate_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                const std::filesystem::path& base_dir, const ValidateOptions& options) {
    validation::Issues issues(name);
    const bool glb = validation::is_glb(bytes, name);
    std::optional<std::span<const std::uint8_t>> bin;
    const json root = validation::json_passes(bytes, glb, issues, bin);
    validation::Context ctx{root, issues};
    ctx.glb = glb;
    ctx.bin = bin ? &*bin : nullptr;
    ctx.base_dir = base_dir;
    ctx.read_files = options.read_external;
    std::string info = "{}";
    std::size_t decoded_count = 0;
    if (!root.is_null() || !issues.has_errors()) {
        validation::structure_passes(ctx);
        if (root.is_object()) {
            validation::check_unused(ctx);  // infos only: compilation leaves it out
            validation::check_uris(ctx);
            std::vector<std::size_t> decoded;
            const auto views = validation::accessor_views(ctx, &decoded);
            const auto uses = validation::accessor_uses(root);
            validation::check_accessor_data(views, uses, issues);
            const auto influences = validation::influences_of(root);
            validation::check_influences(views, influences, issues);
            // Compressed data: decoded by the loader (Draco, meshopt), then the same data checks.
            if (!decoded.empty() && options.decode_compressed && !issues.has_errors()) {
                diag::Reporter loader;
                auto doc = load_from_memory(bytes, name, base_dir, loader);
                if (doc) {
                    const auto decoded_views = validation::model_views(doc->model, &decoded);
                    decoded_count = decoded_views.size();
                    validation::check_accessor_data(decoded_views, uses, issues);
                    validation::check_influences(decoded_views, influences, issues);
                } else {
                    for (const auto& d : loader.diagnostics()) {
                        if (d.severity == diag::Severity::Error) issues.list().push_back(d);
                    }
                }
            }
            info = info_json(root);
        }
    }
    ValidationReport report;
    report.uri = std::filesystem::path(name).filename().string();
    report.mime_type = glb ? "model/gltf-binary" : "model/gltf+json";
    report.info_json = info;
    report.decoded_accessors = decoded_count;
    std::vector<diag::Diagnostic> kept;
    for (auto& d : issues.list()) {
        if (std::find(options.ignore.begin(), options.ignore.end(), d.code) != options.ignore.end()) continue;
        switch (d.severity) {
            case diag::Severity::Error: ++report.errors; break;
            case diag::Severity::Warning: ++report.warnings; break;
            case diag::Severity::Info: ++report.infos; break;
            case diag::Severity::Hint: ++report.hints; break;
        }
        kept.push_back(std::move(d));
    }
    if (options.aggregate) {
        report.issues = aggregate(kept);
    } else {
        for (auto& d : kept) report.issues.push_back({std::move(d), 1, {}});
    }
    if (options.max_issues != 0 && report.issues.size() > options.max_issues) {
        report.issues.resize(options.max_issues);
        report.truncated = true;
    }
    return report;
}

std::optional<ValidationReport> validate_file(const std::filesystem::path& path, const ValidateOptions& options,
                                              diag::Reporter& reporter) {
    auto bytes = fmt::read_file(path);
    if (!bytes) {
        reporter.error("IoError", path.string(), "", bytes.error().message);
        return std::nullopt;
    }
    return validate_bytes(*bytes, path.string(), path.parent_path(), options);
}

std::string validation_report_json(const ValidationReport& r) {
    json messages = json::array();
    for (const auto& i : r.issues) {
        json m = {{"code", i.diagnostic.code},
                  {"message", i.diagnostic.message},
                  {"severity", static_cast<int>(i.diagnostic.severity)}};
        if (i.diagnostic.offset && i.diagnostic.pointer.empty()) {
            m["offset"] = *i.diagnostic.offset;
        } else {
            m["pointer"] = i.diagnostic.pointer;
        }
        if (i.count > 1) m["count"] = i.count;
        messages.push_back(std::move(m));
    }
    json j = {{"uri", r.uri},
              {"mimeType", r.mime_type},
              {"validatorVersion", std::string("gl_asset_gen ") + kValidatorVersion},
              {"issues",
               {{"numErrors", r.errors},
                {"numWarnings", r.warnings},
                {"numInfos", r.infos},
                {"numHints", r.hints},
                {"messages", std::move(messages)},
                {"truncated", r.truncated}}},
              {"info", json::parse(r.info_json)}};
    // Messages quote the input, which need not be UTF-8: invalid bytes become U+FFFD.
    return j.dump(4, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace verve::gl_asset_gen
