// The validator's entry points (validate.h): the passes in order, the decoded-data pass for
// compressed assets, the compile-time subset, and the glTF-Validator report.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "validate_internal.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/validate.h"

namespace verve::gl_asset_gen {
namespace {

using validation::json;

// Views of a tinygltf model's accessors (after decoding): the same data checks as the JSON path.
std::vector<validation::AccessorView> model_views(const tinygltf::Model& m, const std::vector<std::size_t>* only) {
    std::vector<validation::AccessorView> out;
    auto one = [&](std::size_t a) {
        if (a >= m.accessors.size()) return;
        const auto& acc = m.accessors[a];
        validation::AccessorView v;
        v.index = a;
        v.pointer = "/accessors/" + std::to_string(a);
        v.component_type = acc.componentType;
        v.components = type_components(acc.type);
        v.normalized = acc.normalized && acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
        v.count = acc.count;
        const std::uint32_t comp = component_size(acc.componentType);
        if (comp == 0 || v.components == 0 || acc.sparse.isSparse || acc.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) return;
        if (acc.minValues.size() == v.components) v.min = acc.minValues;
        if (acc.maxValues.size() == v.components) v.max = acc.maxValues;
        std::uint32_t bytes = v.components * comp;
        const int rows = acc.type == TINYGLTF_TYPE_MAT2 ? 2 : acc.type == TINYGLTF_TYPE_MAT3 ? 3 : acc.type == TINYGLTF_TYPE_MAT4 ? 4 : 0;
        if (rows != 0) {
            v.rows = static_cast<std::uint32_t>(rows);
            v.column_stride = (v.rows * comp + 3) / 4 * 4;
            bytes = v.column_stride * v.rows;
        }
        if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= m.bufferViews.size()) return;
        const auto& view = m.bufferViews[static_cast<std::size_t>(acc.bufferView)];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m.buffers.size()) return;
        const auto& data = m.buffers[static_cast<std::size_t>(view.buffer)].data;
        const std::uint64_t stride = view.byteStride != 0 ? view.byteStride : bytes;
        if (stride < bytes || v.count == 0 || v.count > view.byteLength || acc.byteOffset > view.byteLength) return;
        const std::uint32_t last = rows != 0 ? v.column_stride * (v.rows - 1) + v.rows * comp : bytes;
        const std::uint64_t need = acc.byteOffset + stride * (v.count - 1) + last;
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset || need > view.byteLength) return;
        v.data = data.data() + view.byteOffset + acc.byteOffset;
        v.stride = stride;
        out.push_back(std::move(v));
    };
    if (only) {
        for (std::size_t a : *only) one(a);
    } else {
        for (std::size_t a = 0; a < m.accessors.size(); ++a) one(a);
    }
    return out;
}

// The uses of a model's accessors (as accessor_uses does for JSON).
std::vector<validation::AccessorUse> model_uses(const tinygltf::Model& m) {
    using K = validation::AccessorUse::Kind;
    std::vector<validation::AccessorUse> uses;
    auto add = [&](K kind, int a, std::string p, std::uint64_t vertices = 0, bool cubic = false) {
        if (a >= 0 && static_cast<std::size_t>(a) < m.accessors.size())
            uses.push_back({kind, static_cast<std::size_t>(a), std::move(p), vertices, cubic});
    };
    for (std::size_t i = 0; i < m.meshes.size(); ++i) {
        for (std::size_t k = 0; k < m.meshes[i].primitives.size(); ++k) {
            const auto& prim = m.meshes[i].primitives[k];
            const std::string pp = "/meshes/" + std::to_string(i) + "/primitives/" + std::to_string(k);
            std::uint64_t vertices = 0;
            const auto pos = prim.attributes.find("POSITION");
            if (pos != prim.attributes.end() && pos->second >= 0 && static_cast<std::size_t>(pos->second) < m.accessors.size())
                vertices = m.accessors[static_cast<std::size_t>(pos->second)].count;
            add(K::Indices, prim.indices, pp + "/indices", vertices);
            for (const auto& [name, a] : prim.attributes) {
                const std::string p = pp + "/attributes/" + diag::pointer_token(name);
                if (name == "NORMAL") add(K::Normal, a, p);
                else if (name == "TANGENT") add(K::Tangent, a, p);
                else if (name.rfind("COLOR_", 0) == 0) add(K::Color, a, p);
                else if (name.rfind("WEIGHTS_", 0) == 0) add(K::Weights, a, p);
            }
        }
    }
    for (std::size_t a = 0; a < m.animations.size(); ++a) {
        const auto& anim = m.animations[a];
        for (std::size_t s = 0; s < anim.samplers.size(); ++s)
            add(K::AnimationInput, anim.samplers[s].input, "/animations/" + std::to_string(a) + "/samplers/" + std::to_string(s) + "/input");
        for (std::size_t c = 0; c < anim.channels.size(); ++c) {
            const auto& ch = anim.channels[c];
            if (ch.target_path != "rotation" || ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size()) continue;
            const auto& sm = anim.samplers[static_cast<std::size_t>(ch.sampler)];
            add(K::AnimationRotation, sm.output, "/animations/" + std::to_string(a) + "/channels/" + std::to_string(c) + "/sampler", 0,
                sm.interpolation == "CUBICSPLINE");
        }
    }
    for (std::size_t s = 0; s < m.skins.size(); ++s)
        add(K::InverseBindMatrices, m.skins[s].inverseBindMatrices, "/skins/" + std::to_string(s) + "/inverseBindMatrices");
    for (std::size_t n = 0; n < m.nodes.size(); ++n) {
        const auto e = m.nodes[n].extensions.find("EXT_mesh_gpu_instancing");
        if (e == m.nodes[n].extensions.end() || !e->second.Has("attributes")) continue;
        const auto& attrs = e->second.Get("attributes");
        if (attrs.Has("ROTATION") && attrs.Get("ROTATION").IsInt()) {
            add(K::InstanceRotation, attrs.Get("ROTATION").GetNumberAsInt(),
                "/nodes/" + std::to_string(n) + "/extensions/EXT_mesh_gpu_instancing/attributes/ROTATION");
        }
    }
    return uses;
}

bool is_glb(const std::vector<std::uint8_t>& bytes, const std::string& name) {
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return true;
    const auto dot = name.rfind('.');
    if (dot == std::string::npos) return false;
    std::string ext = name.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".glb";
}

// The JSON-level passes (GLB container, JSON, schema, extensions, references, layout). Returns
// the parsed root (null when the file is not readable JSON).
json json_passes(const std::vector<std::uint8_t>& bytes, bool glb, validation::Issues& issues,
                 std::optional<std::span<const std::uint8_t>>& bin) {
    std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (glb) {
        auto parts = validation::check_glb(bytes, issues);
        if (parts.fatal) return json();
        text = parts.json;
        bin = std::move(parts.bin);
    }
    if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xef && static_cast<unsigned char>(text[1]) == 0xbb &&
        static_cast<unsigned char>(text[2]) == 0xbf) {
        issues.add("INVALID_JSON", "", "Invalid JSON data. Parser output: BOM found at the beginning of UTF-8 stream.");
        return json();
    }
    // A number too large for a double (1e309, which a writer may emit for infinity) stops
    // nlohmann's parser; each one is replaced by +-DBL_MAX, which the checks read as infinite.
    std::string patched;
    for (int attempt = 0; attempt < 1000; ++attempt) {
        try {
            return json::parse(text.begin(), text.end());
        } catch (const json::parse_error& e) {
            issues.add("INVALID_JSON", "", std::string("Invalid JSON data. Parser output: ") + e.what());
            return json();
        } catch (const json::out_of_range& e) {
            if (patched.empty()) patched.assign(text);
            // The first number token that overflows a double.
            const std::string digits = "0123456789+-eE.";
            bool found = false;
            for (std::size_t i = 0; i + 1 < patched.size() && !found; ++i) {
                if (digits.find(patched[i]) == std::string::npos) continue;
                std::size_t j = i;
                while (j < patched.size() && digits.find(patched[j]) != std::string::npos) ++j;
                const std::string token = patched.substr(i, j - i);
                char* stop = nullptr;
                errno = 0;
                const double d = std::strtod(token.c_str(), &stop);
                if (errno == ERANGE && std::isinf(d)) {
                    patched.replace(i, j - i, d > 0 ? "1.7976931348623157e308" : "-1.7976931348623157e308");
                    found = true;
                }
                i = j;
            }
            if (!found) {
                issues.add("INVALID_JSON", "", std::string("Invalid JSON data. Parser output: ") + e.what());
                return json();
            }
            text = patched;
        }
    }
    issues.add("INVALID_JSON", "", "Invalid JSON data. Parser output: too many numbers out of range.");
    return json();
}

void structure_passes(validation::Context& ctx) {
    validation::check_schema(ctx);
    if (!ctx.root.is_object()) return;
    validation::check_extensions(ctx);
    validation::check_references(ctx);
    validation::check_skins(ctx);
    validation::check_animations(ctx);
    validation::check_object_rules(ctx);
    validation::check_accessor_layout(ctx);
}

std::string info_json(const json& root) {
    json info = json::object();
    if (!root.is_object()) return info.dump(-1, ' ', false, json::error_handler_t::replace);
    const auto asset = root.find("asset");
    if (asset != root.end() && asset->is_object()) {
        if (asset->contains("version") && (*asset)["version"].is_string()) info["version"] = (*asset)["version"];
        if (asset->contains("generator") && (*asset)["generator"].is_string()) info["generator"] = (*asset)["generator"];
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
                        if (const json* a = validation::element(root, "accessors", *i)) n = validation::get_or(*a, "count", std::uint64_t{0});
                    }
                }
                vertices += n;
                std::uint64_t elements = n;
                if (prim.contains("indices")) {
                    if (const auto i = validation::as_index(prim["indices"])) {
                        if (const json* a = validation::element(root, "accessors", *i)) elements = validation::get_or(*a, "count", std::uint64_t{0});
                    }
                }
                const long mode = validation::get_or(prim, "mode", 4L);
                if (mode == 4) triangles += elements / 3;
                else if ((mode == 5 || mode == 6) && elements >= 3) triangles += elements - 2;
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
    const bool glb = is_glb(bytes, name);
    std::optional<std::span<const std::uint8_t>> bin;
    const json root = json_passes(bytes, glb, issues, bin);
    validation::Context ctx{root, issues};
    ctx.glb = glb;
    ctx.bin = bin ? &*bin : nullptr;
    ctx.base_dir = base_dir;
    ctx.read_files = options.read_external;
    std::string info = "{}";
    std::size_t decoded_count = 0;
    if (!root.is_null() || !issues.has_errors()) {
        structure_passes(ctx);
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
                    const auto decoded_views = model_views(doc->model, &decoded);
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

bool validate_for_compile(const std::vector<std::uint8_t>& bytes, const std::string& file, diag::Reporter& reporter,
                          json* root_out, bool strict) {
    validation::Issues issues(file);
    std::optional<std::span<const std::uint8_t>> bin;
    const bool glb = is_glb(bytes, file);
    json root = json_passes(bytes, glb, issues, bin);
    if (!root.is_null()) {
        validation::Context ctx{root, issues};
        ctx.glb = glb;
        ctx.bin = bin ? &*bin : nullptr;
        ctx.read_files = false;
        structure_passes(ctx);
    }
    bool ok = true;
    for (auto& d : issues.list()) {
        if (d.severity != diag::Severity::Error) continue;
        if (to_compile_diagnostic(d, strict)) ok = false;
        reporter.add(std::move(d));
    }
    if (root_out != nullptr) *root_out = std::move(root);
    return ok;
}

void validate_model_data(const Document& doc, diag::Reporter& reporter, bool strict) {
    validation::Issues issues(doc.file);
    const auto views = model_views(doc.model, nullptr);
    validation::check_accessor_data(views, model_uses(doc.model), issues);
    validation::check_influences(views, validation::influences_of(doc.model), issues);
    const bool webp = std::find(doc.model.extensionsUsed.begin(), doc.model.extensionsUsed.end(), "EXT_texture_webp") !=
                      doc.model.extensionsUsed.end();
    for (std::size_t i = 0; i < doc.model.images.size() && i < doc.image_bytes.size(); ++i) {
        const auto& im = doc.model.images[i];
        if (doc.image_bytes[i].empty()) continue;  // unreadable: validate() reports IoError
        validation::check_image_content(
            validation::ImageFacts{i, doc.image_bytes[i], im.mimeType, im.bufferView >= 0 ? std::string() : im.uri,
                                   validation::data_uri_media_type(im.uri), webp},
            issues);
    }
    for (auto& d : issues.list()) {
        if (d.severity != diag::Severity::Error) continue;
        to_compile_diagnostic(d, strict);
        reporter.add(std::move(d));
    }
}

}  // namespace verve::gl_asset_gen
