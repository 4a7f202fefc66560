// The validator's passes in order, and compilation's two uses of them (validate.h): the
// structural passes before parsing and the data pass on the loaded model. The validator's own
// report (validate_bytes, with the decoded-data pass for compressed assets) is
// output/validation_report.cpp.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "validate_internal.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace validation {

// The passes both entry points run (validate_internal.h): here, and in
// output/validation_report.cpp (the validator's report, which also decodes compressed data).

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
        if (comp == 0 || v.components == 0 || acc.sparse.isSparse ||
            acc.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
            return;
        if (acc.minValues.size() == v.components) v.min = acc.minValues;
        if (acc.maxValues.size() == v.components) v.max = acc.maxValues;
        std::uint32_t bytes = v.components * comp;
        const int rows = acc.type == TINYGLTF_TYPE_MAT2   ? 2
                         : acc.type == TINYGLTF_TYPE_MAT3 ? 3
                         : acc.type == TINYGLTF_TYPE_MAT4 ? 4
                                                          : 0;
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
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset || need > view.byteLength)
            return;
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

bool is_glb(const std::vector<std::uint8_t>& bytes, const std::string& name) {
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return true;
    const auto dot = name.rfind('.');
    if (dot == std::string::npos) return false;
    std::string ext = name.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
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
    if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xef &&
        static_cast<unsigned char>(text[1]) == 0xbb && static_cast<unsigned char>(text[2]) == 0xbf) {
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

}  // namespace validation

namespace {

using validation::json;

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
            if (pos != prim.attributes.end() && pos->second >= 0 &&
                static_cast<std::size_t>(pos->second) < m.accessors.size())
                vertices = m.accessors[static_cast<std::size_t>(pos->second)].count;
            add(K::Indices, prim.indices, pp + "/indices", vertices);
            for (const auto& [name, a] : prim.attributes) {
                const std::string p = pp + "/attributes/" + diag::pointer_token(name);
                if (name == "NORMAL")
                    add(K::Normal, a, p);
                else if (name == "TANGENT")
                    add(K::Tangent, a, p);
                else if (name.rfind("COLOR_", 0) == 0)
                    add(K::Color, a, p);
                else if (name.rfind("WEIGHTS_", 0) == 0)
                    add(K::Weights, a, p);
            }
        }
    }
    for (std::size_t a = 0; a < m.animations.size(); ++a) {
        const auto& anim = m.animations[a];
        for (std::size_t s = 0; s < anim.samplers.size(); ++s)
            add(K::AnimationInput, anim.samplers[s].input,
                "/animations/" + std::to_string(a) + "/samplers/" + std::to_string(s) + "/input");
        for (std::size_t c = 0; c < anim.channels.size(); ++c) {
            const auto& ch = anim.channels[c];
            if (ch.target_path != "rotation" || ch.sampler < 0 ||
                static_cast<std::size_t>(ch.sampler) >= anim.samplers.size())
                continue;
            const auto& sm = anim.samplers[static_cast<std::size_t>(ch.sampler)];
            add(K::AnimationRotation, sm.output,
                "/animations/" + std::to_string(a) + "/channels/" + std::to_string(c) + "/sampler", 0,
                sm.interpolation == "CUBICSPLINE");
        }
    }
    for (std::size_t s = 0; s < m.skins.size(); ++s)
        add(K::InverseBindMatrices, m.skins[s].inverseBindMatrices,
            "/skins/" + std::to_string(s) + "/inverseBindMatrices");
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

}  // namespace

bool validate_for_compile(const std::vector<std::uint8_t>& bytes, const std::string& file, diag::Reporter& reporter,
                          json* root_out, bool strict) {
    validation::Issues issues(file);
    std::optional<std::span<const std::uint8_t>> bin;
    const bool glb = validation::is_glb(bytes, file);
    json root = validation::json_passes(bytes, glb, issues, bin);
    if (!root.is_null()) {
        validation::Context ctx{root, issues};
        ctx.glb = glb;
        ctx.bin = bin ? &*bin : nullptr;
        ctx.read_files = false;
        validation::structure_passes(ctx);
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
    const auto views = validation::model_views(doc.model, nullptr);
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
