// Materials (see materials.h).
#include "verve/gl_asset_gen/textures/materials.h"

#include <cmath>

namespace verve::gl_asset_gen {
namespace {

using vmesh::TextureSlot;

double number_or(const tinygltf::Value& obj, const char* key, double fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

std::array<double, 2> pair_or(const tinygltf::Value& obj, const char* key, std::array<double, 2> fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber()) return fallback;
    return {v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble()};
}

struct SlotIn {
    int index = -1;
    int texcoord = 0;
    const tinygltf::ExtensionMap* extensions = nullptr;
};

void fill_slot(MaterialPlan& plan, TextureSlot slot, const SlotIn& in, const std::string& pointer) {
    const auto s = static_cast<std::size_t>(slot);
    if (in.index < 0) return;
    plan.texture[s] = in.index;
    plan.pointer[s] = pointer;
    auto& tt = plan.material.slots[s];
    tt.texcoord = static_cast<std::uint32_t>(std::max(in.texcoord, 0));
    if (in.extensions != nullptr) {
        const auto it = in.extensions->find("KHR_texture_transform");
        if (it != in.extensions->end()) {
            const auto& ext = it->second;
            tt.matrix = texture_transform_matrix(pair_or(ext, "offset", {0, 0}), number_or(ext, "rotation", 0),
                                                 pair_or(ext, "scale", {1, 1}));
            if (ext.IsObject() && ext.Has("texCoord") && ext.Get("texCoord").IsInt()) {
                tt.texcoord = static_cast<std::uint32_t>(std::max(ext.Get("texCoord").GetNumberAsInt(), 0));
            }
        }
    }
}

float to_f(double d) {
    return static_cast<float>(d);
}

}  // namespace

std::array<float, 6> texture_transform_matrix(const std::array<double, 2>& offset, double rotation,
                                              const std::array<double, 2>& scale) {
    // KHR_texture_transform: T * R * S with R = [cos sin; -sin cos] (row-major as in the spec).
    const double c = std::cos(rotation), s = std::sin(rotation);
    return {to_f(c * scale[0]), to_f(-s * scale[0]), to_f(s * scale[1]),
            to_f(c * scale[1]), to_f(offset[0]),     to_f(offset[1])};
}

void apply_uv_transform(std::vector<float>& uv, const std::array<float, 6>& m) {
    for (std::size_t i = 0; i + 1 < uv.size(); i += 2) {
        const double u = uv[i], v = uv[i + 1];
        uv[i] = to_f(m[0] * u + m[2] * v + m[4]);
        uv[i + 1] = to_f(m[1] * u + m[3] * v + m[5]);
    }
}

MaterialPlan plan_material(const Document& doc, int index, diag::Reporter& reporter) {
    MaterialPlan plan;
    if (index < 0) return plan;
    const auto& m = doc.model.materials[static_cast<std::size_t>(index)];
    const std::string ptr = "/materials/" + std::to_string(index);
    auto& out = plan.material;
    const auto& pbr = m.pbrMetallicRoughness;
    for (std::size_t i = 0; i < 4 && i < pbr.baseColorFactor.size(); ++i)
        out.base_color_factor[i] = to_f(pbr.baseColorFactor[i]);
    for (std::size_t i = 0; i < 3 && i < m.emissiveFactor.size(); ++i)
        out.emissive_factor[i] = to_f(m.emissiveFactor[i]);
    out.metallic_factor = to_f(pbr.metallicFactor);
    out.roughness_factor = to_f(pbr.roughnessFactor);
    out.normal_scale = to_f(m.normalTexture.scale);
    out.occlusion_strength = to_f(m.occlusionTexture.strength);
    out.alpha_cutoff = to_f(m.alphaCutoff);
    out.double_sided = m.doubleSided;
    if (m.alphaMode == "MASK") {
        out.alpha_mode = vmesh::AlphaMode::Mask;
    } else if (m.alphaMode == "BLEND") {
        out.alpha_mode = vmesh::AlphaMode::Blend;
    } else if (!m.alphaMode.empty() && m.alphaMode != "OPAQUE") {
        reporter.warning("VALUE_NOT_IN_LIST", doc.file, ptr + "/alphaMode",
                         "is \"" + m.alphaMode + "\", treated as OPAQUE");
    }
    const auto es = m.extensions.find("KHR_materials_emissive_strength");
    if (es != m.extensions.end()) out.emissive_strength = to_f(number_or(es->second, "emissiveStrength", 1.0));

    fill_slot(plan, TextureSlot::Base,
              {pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, &pbr.baseColorTexture.extensions},
              ptr + "/pbrMetallicRoughness/baseColorTexture");
    fill_slot(plan, TextureSlot::MetallicRoughness,
              {pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
               &pbr.metallicRoughnessTexture.extensions},
              ptr + "/pbrMetallicRoughness/metallicRoughnessTexture");
    fill_slot(plan, TextureSlot::Normal, {m.normalTexture.index, m.normalTexture.texCoord, &m.normalTexture.extensions},
              ptr + "/normalTexture");
    fill_slot(plan, TextureSlot::Emissive,
              {m.emissiveTexture.index, m.emissiveTexture.texCoord, &m.emissiveTexture.extensions},
              ptr + "/emissiveTexture");
    fill_slot(plan, TextureSlot::Occlusion,
              {m.occlusionTexture.index, m.occlusionTexture.texCoord, &m.occlusionTexture.extensions},
              ptr + "/occlusionTexture");

    // One shared, non-identity transform on one texcoord set: bake it into the UVs.
    std::optional<vmesh::TextureTransform> shared;
    bool same = true;
    for (std::size_t s = 0; s < vmesh::kTextureSlotCount; ++s) {
        if (plan.texture[s] < 0) continue;
        const auto& tt = out.slots[s];
        if (!shared) {
            shared = tt;
        } else if (shared->texcoord != tt.texcoord || shared->matrix != tt.matrix) {
            same = false;
        }
    }
    const std::array<float, 6> identity{1, 0, 0, 1, 0, 0};
    if (shared && same && shared->matrix != identity) {
        plan.baked_transform = shared->matrix;
        plan.baked_texcoord = shared->texcoord;
        for (auto& tt : out.slots) tt.matrix = identity;
    }
    return plan;
}

}  // namespace verve::gl_asset_gen
