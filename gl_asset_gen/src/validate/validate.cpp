// The validation pass (see validate.h).
#include "verve/gl_asset_gen/validate/validate.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "verve/gl_asset_gen/textures/materials.h"

namespace verve::gl_asset_gen {
namespace {

std::string idx(std::size_t i) {
    return std::to_string(i);
}

struct Checker {
    const Document& doc;
    diag::Reporter& r;

    void error(const char* code, const std::string& pointer, const std::string& message) {
        r.error(code, doc.file, pointer, message);
    }

    void texture_ref(int index, const std::string& info_pointer) {
        const std::size_t n = doc.model.textures.size();
        if (index < 0 || static_cast<std::size_t>(index) >= n) {
            error(
                "BadTexIndex", info_pointer + "/index",
                "is " + std::to_string(index) + ", but the asset has " + idx(n) + (n == 1 ? " texture" : " textures"));
        }
    }

    void textures() {
        const auto& m = doc.model;
        for (std::size_t i = 0; i < m.images.size(); ++i) {
            const auto& im = m.images[i];
            if (im.bufferView < 0 && !im.uri.empty() && im.uri.rfind("data:", 0) != 0 && doc.image_bytes[i].empty()) {
                error("IoError", "/images/" + idx(i) + "/uri", "cannot read the image file \"" + im.uri + "\"");
            }
        }
        for (std::size_t i = 0; i < m.textures.size(); ++i) {
            const auto& t = m.textures[i];
            const std::string p = "/textures/" + idx(i);
            if (t.source >= 0 && static_cast<std::size_t>(t.source) >= m.images.size()) {
                error("BadTexIndex", p + "/source",
                      "is " + std::to_string(t.source) + ", but the asset has " + idx(m.images.size()) + " images");
            }
            if (t.sampler >= 0 && static_cast<std::size_t>(t.sampler) >= m.samplers.size()) {
                error(
                    "BadTexIndex", p + "/sampler",
                    "is " + std::to_string(t.sampler) + ", but the asset has " + idx(m.samplers.size()) + " samplers");
            }
        }
    }

    void materials() {
        const auto& m = doc.model;
        for (std::size_t i = 0; i < m.materials.size(); ++i) {
            const auto& mat = m.materials[i];
            const std::string p = "/materials/" + idx(i);
            struct Info {
                int index;
                int texcoord;
                std::string pointer;
            };
            const Info infos[] = {
                {mat.pbrMetallicRoughness.baseColorTexture.index, mat.pbrMetallicRoughness.baseColorTexture.texCoord,
                 p + "/pbrMetallicRoughness/baseColorTexture"},
                {mat.pbrMetallicRoughness.metallicRoughnessTexture.index,
                 mat.pbrMetallicRoughness.metallicRoughnessTexture.texCoord,
                 p + "/pbrMetallicRoughness/metallicRoughnessTexture"},
                {mat.normalTexture.index, mat.normalTexture.texCoord, p + "/normalTexture"},
                {mat.occlusionTexture.index, mat.occlusionTexture.texCoord, p + "/occlusionTexture"},
                {mat.emissiveTexture.index, mat.emissiveTexture.texCoord, p + "/emissiveTexture"},
            };
            // tinygltf keeps -1 for an absent textureInfo; a present one with a negative index
            // cannot be told apart, and the schema's minimum of 0 makes it invalid anyway.
            for (const auto& info : infos) {
                if (info.index == -1) continue;
                texture_ref(info.index, info.pointer);
                if (info.texcoord > 1) {
                    error("UnsupportedTexCoord", info.pointer + "/texCoord",
                          "is " + std::to_string(info.texcoord) + ", but vmesh stores TEXCOORD_0 and TEXCOORD_1 only");
                }
            }
        }
    }

    void extensions() {
        const auto& m = doc.model;
        for (std::size_t i = 0; i < m.extensionsRequired.size(); ++i) {
            if (!extension_supported(m.extensionsRequired[i])) {
                error("UNSUPPORTED_EXTENSION", "/extensionsRequired/" + idx(i),
                      m.extensionsRequired[i] + " is required by the asset, but gl_asset_gen does not support it yet");
            }
        }
        for (std::size_t i = 0; i < m.extensionsUsed.size(); ++i) {
            if (!extension_supported(m.extensionsUsed[i])) {
                r.warning("UNSUPPORTED_EXTENSION", doc.file, "/extensionsUsed/" + idx(i),
                          m.extensionsUsed[i] + " is not supported and is ignored (the asset renders without it)");
            }
        }
    }

    static bool all_finite(const std::vector<double>& v) {
        for (double d : v) {
            if (!std::isfinite(d)) return false;
        }
        return true;
    }

    void nodes() {
        const auto& m = doc.model;
        std::vector<int> parent(m.nodes.size(), -1);
        for (std::size_t i = 0; i < m.nodes.size(); ++i) {
            const auto& n = m.nodes[i];
            const std::string p = "/nodes/" + idx(i);
            if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) >= m.meshes.size()) {
                error("UNRESOLVED_REFERENCE", p + "/mesh",
                      "is " + std::to_string(n.mesh) + ", but the asset has " + idx(m.meshes.size()) + " meshes");
            }
            if (!all_finite(n.matrix) || !all_finite(n.translation) || !all_finite(n.rotation) ||
                !all_finite(n.scale)) {
                error("NonFiniteTransform", p, "the node's transform holds NaN or infinity");
            }
            if (n.matrix.size() == 16 && (!n.translation.empty() || !n.rotation.empty() || !n.scale.empty())) {
                r.warning("NODE_MATRIX_TRS", doc.file, p, "has both matrix and TRS properties; the matrix is used");
            }
            for (std::size_t k = 0; k < n.children.size(); ++k) {
                const int c = n.children[k];
                if (c < 0 || static_cast<std::size_t>(c) >= m.nodes.size()) {
                    error("UNRESOLVED_REFERENCE", p + "/children/" + idx(k),
                          "is " + std::to_string(c) + ", but the asset has " + idx(m.nodes.size()) + " nodes");
                } else if (parent[static_cast<std::size_t>(c)] != -1) {
                    error("NODE_PARENT_OVERRIDE", p + "/children/" + idx(k),
                          "node " + std::to_string(c) + " already has parent " +
                              std::to_string(parent[static_cast<std::size_t>(c)]));
                } else {
                    parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
                }
            }
        }
        // A loop: walking up from any node comes back to it.
        for (std::size_t i = 0; i < m.nodes.size(); ++i) {
            int cur = parent[i];
            std::size_t steps = 0;
            while (cur != -1 && steps <= m.nodes.size()) {
                if (static_cast<std::size_t>(cur) == i) {
                    error("NODE_LOOP", "/nodes/" + idx(i), "the node is its own ancestor");
                    break;
                }
                cur = parent[static_cast<std::size_t>(cur)];
                ++steps;
            }
        }
        for (std::size_t s = 0; s < m.scenes.size(); ++s) {
            for (std::size_t k = 0; k < m.scenes[s].nodes.size(); ++k) {
                const int n = m.scenes[s].nodes[k];
                const std::string p = "/scenes/" + idx(s) + "/nodes/" + idx(k);
                if (n < 0 || static_cast<std::size_t>(n) >= m.nodes.size()) {
                    error("UNRESOLVED_REFERENCE", p,
                          "is " + std::to_string(n) + ", but the asset has " + idx(m.nodes.size()) + " nodes");
                } else if (parent[static_cast<std::size_t>(n)] != -1) {
                    error("SCENE_NON_ROOT_NODE", p, "node " + std::to_string(n) + " is not a root node");
                }
            }
        }
        if (m.defaultScene >= 0 && static_cast<std::size_t>(m.defaultScene) >= m.scenes.size()) {
            error("UNRESOLVED_REFERENCE", "/scene",
                  "is " + std::to_string(m.defaultScene) + ", but the asset has " + idx(m.scenes.size()) + " scenes");
        }
    }

    void meshes() {
        const auto& m = doc.model;
        for (std::size_t i = 0; i < m.meshes.size(); ++i) {
            for (std::size_t k = 0; k < m.meshes[i].primitives.size(); ++k) {
                const auto& prim = m.meshes[i].primitives[k];
                const std::string p = "/meshes/" + idx(i) + "/primitives/" + idx(k);
                if (prim.material >= 0 && static_cast<std::size_t>(prim.material) >= m.materials.size()) {
                    error("UNRESOLVED_REFERENCE", p + "/material",
                          "is " + std::to_string(prim.material) + ", but the asset has " + idx(m.materials.size()) +
                              " materials");
                    continue;
                }
                if (prim.material < 0) continue;
                diag::Reporter quiet;
                const MaterialPlan plan = plan_material(doc, prim.material, quiet);
                for (std::size_t s = 0; s < vmesh::kTextureSlotCount; ++s) {
                    if (plan.texture[s] < 0) continue;
                    const std::uint32_t set = plan.material.slots[s].texcoord;
                    if (set > 1) continue;  // UnsupportedTexCoord, reported with the material
                    const std::string attr = "TEXCOORD_" + std::to_string(set);
                    if (prim.attributes.find(attr) == prim.attributes.end()) {
                        error("MissingTexCoord", p + "/attributes",
                              "material " + std::to_string(prim.material) + " samples " + attr + " (" +
                                  plan.pointer[s] + "), which the primitive lacks");
                    }
                }
            }
        }
    }
};

}  // namespace

bool extension_supported(std::string_view name) {
    return name == "KHR_mesh_quantization" || name == "KHR_texture_transform" ||
           // converted to metallic-roughness before compilation (spec_gloss.h)
           name == "KHR_materials_pbrSpecularGlossiness" || name == "KHR_materials_emissive_strength" ||
           name == "EXT_mesh_gpu_instancing" ||
           name == "EXT_texture_webp" ||  // its WebP sources are decoded (textures.cpp)
           // decoded right after loading (decompress.h)
           name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression" ||
           name == "KHR_meshopt_compression";
}

namespace {

// preflight's checks on the parsed JSON (an object, or null when it did not parse).
bool preflight_parsed(const nlohmann::json& j, const std::string& file, diag::Reporter& reporter) {
    if (!j.is_object()) return true;
    bool ok = true;
    // tinygltf hands an image's buffer view to the image loader without checking that it lies
    // inside its buffer: check it here, before parsing, so a malformed file cannot make it read
    // out of bounds.
    const auto images = j.find("images");
    const auto views = j.find("bufferViews");
    const auto buffers = j.find("buffers");
    if (images != j.end() && images->is_array() && views != j.end() && views->is_array() && buffers != j.end() &&
        buffers->is_array()) {
        for (const auto& image : *images) {
            if (!image.is_object() || !image.contains("bufferView") || !image["bufferView"].is_number_unsigned())
                continue;
            const auto v = image["bufferView"].get<std::size_t>();
            if (v >= views->size() || !(*views)[v].is_object()) continue;  // tinygltf reports it
            const nlohmann::json& view = (*views)[v];
            const std::uint64_t offset = view.contains("byteOffset") && view["byteOffset"].is_number_unsigned()
                                             ? view["byteOffset"].get<std::uint64_t>()
                                             : 0;
            const std::uint64_t length = view.contains("byteLength") && view["byteLength"].is_number_unsigned()
                                             ? view["byteLength"].get<std::uint64_t>()
                                             : 0;
            const std::size_t b = view.contains("buffer") && view["buffer"].is_number_unsigned()
                                      ? view["buffer"].get<std::size_t>()
                                      : buffers->size();
            if (b >= buffers->size() || !(*buffers)[b].is_object() || !(*buffers)[b].contains("byteLength") ||
                !(*buffers)[b]["byteLength"].is_number_unsigned()) {
                continue;
            }
            const auto size = (*buffers)[b]["byteLength"].get<std::uint64_t>();
            if (offset > size || length > size - offset) {
                reporter.error("BUFFER_VIEW_TOO_LONG", file, "/bufferViews/" + idx(v),
                               "byteOffset " + std::to_string(offset) + " + byteLength " + std::to_string(length) +
                                   " exceeds buffer " + std::to_string(b) + "'s byteLength " + std::to_string(size));
                ok = false;
            }
        }
    }
    const auto it = j.find("extensionsRequired");
    if (it == j.end() || !it->is_array()) return ok;
    for (std::size_t i = 0; i < it->size(); ++i) {
        const auto& name = (*it)[i];
        if (name.is_string() && !extension_supported(name.get<std::string>())) {
            reporter.error(
                "UNSUPPORTED_EXTENSION", file, "/extensionsRequired/" + idx(i),
                name.get<std::string>() + " is required by the asset, but gl_asset_gen does not support it yet");
            ok = false;
        }
    }
    return ok;
}

}  // namespace

bool preflight(const std::vector<std::uint8_t>& bytes, const std::string& file, diag::Reporter& reporter,
               nlohmann::json* root, bool strict) {
    // The validator's structural passes first: compiling and `gl_asset_gen validate` refuse the
    // same files for the same reasons. They parse the JSON (the one parse of it besides
    // tinygltf's); what they let through is an object.
    nlohmann::json parsed;
    if (!validate_for_compile(bytes, file, reporter, &parsed, strict)) return false;
    const bool ok = preflight_parsed(parsed, file, reporter);
    if (root != nullptr) *root = std::move(parsed);
    return ok;
}
void validate_structure(const Document& doc, diag::Reporter& reporter) {
    Checker c{doc, reporter};
    c.extensions();
    c.textures();
    c.materials();
    c.nodes();
    c.meshes();
}

void validate(const Document& doc, diag::Reporter& reporter, bool strict) {
    validate_structure(doc, reporter);
    if (!reporter.has_errors()) validate_model_data(doc, reporter, strict);
}

}  // namespace verve::gl_asset_gen
