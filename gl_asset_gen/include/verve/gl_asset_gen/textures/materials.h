// Materials: glTF metallic-roughness materials to vmesh materials.
//
// Kept: base colour factor and texture, metallic and roughness factors and their texture, normal
// texture and scale, occlusion texture and strength, emissive factor and texture with
// KHR_materials_emissive_strength, alpha mode and cutoff, double-sided. KHR_texture_transform is
// read per texture slot (offset, rotation, scale, texCoord override) as the 2x3 matrix
// T * R * S of the extension's specification; when every textured slot of the material uses the
// same texcoord set and the same transform, that transform is baked into the UVs instead
// (`baked_transform`) and the slots keep the identity.
//
// Texture indices are not checked here: validate() has already rejected out-of-range ones.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/document.h"

namespace verve::gl_asset_gen {

struct MaterialPlan {
    vmesh::Material material;  // slots[s].texcoord / .matrix filled; textures are resolved later
    // glTF texture index per vmesh::TextureSlot, or -1 (the "missing map" sentinel).
    std::array<int, vmesh::kTextureSlotCount> texture{-1, -1, -1, -1, -1};
    // The JSON pointer of each slot's textureInfo (for diagnostics), "" when absent.
    std::array<std::string, vmesh::kTextureSlotCount> pointer;
    // Set when one transform serves every textured slot and is to be applied to the UVs of
    // `baked_texcoord` (0 or 1) before tangents are generated.
    std::optional<std::array<float, 6>> baked_transform;
    std::uint32_t baked_texcoord = 0;
};

// The plan for material `index` (-1: the glTF default material, all factors 1, opaque).
MaterialPlan plan_material(const Document& doc, int index, diag::Reporter& reporter);

// The KHR_texture_transform matrix (column-major 2x3) of offset, rotation (radians) and scale.
std::array<float, 6> texture_transform_matrix(const std::array<double, 2>& offset, double rotation,
                                              const std::array<double, 2>& scale);

// uv' = M (u, v, 1) for every pair in `uv`.
void apply_uv_transform(std::vector<float>& uv, const std::array<float, 6>& m);

}  // namespace verve::gl_asset_gen
