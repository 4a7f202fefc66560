#include "verve/gl_asset_gen/geometry/variants.h"

#include <algorithm>

namespace verve::gl_asset_gen {

std::uint32_t variant_bits(const Slots& slots, bool instanced, bool morph) {
    std::uint32_t bits = vmesh::kVariantPbr;
    if (slots[static_cast<std::size_t>(vmesh::TextureSlot::Normal)] != vmesh::kNoTexture)
        bits |= vmesh::kVariantNormalMap;
    if (slots[static_cast<std::size_t>(vmesh::TextureSlot::Emissive)] != vmesh::kNoTexture)
        bits |= vmesh::kVariantEmissive;
    if (instanced) bits |= vmesh::kVariantInstanced;
    if (morph) bits |= vmesh::kVariantMorph;
    return bits;
}

StreamNeeds stream_needs(const Slots& slots, const vmesh::Material& material) {
    StreamNeeds n;
    for (std::size_t s = 0; s < vmesh::kTextureSlotCount; ++s) {
        if (slots[s] == vmesh::kNoTexture) continue;
        if (material.slots[s].texcoord == 0) n.uv0 = true;
        if (material.slots[s].texcoord == 1) n.uv1 = true;
    }
    n.tangent = slots[static_cast<std::size_t>(vmesh::TextureSlot::Normal)] != vmesh::kNoTexture;
    return n;
}

void prune_streams(Geometry& g, const StreamNeeds& needs) {
    if (!needs.tangent) g.tangent.clear();
    if (!needs.uv0) g.uv0.clear();
    if (!needs.uv1) g.uv1.clear();
    // Both runtimes draw an absent colour stream as white (1, 1, 1, 1): an all-white one changes no
    // pixel, and leaving it out lets the primitive merge with those without colours.
    if (std::all_of(g.color.begin(), g.color.end(), [](float c) { return c == 1.0f; })) g.color.clear();
}

}  // namespace verve::gl_asset_gen
