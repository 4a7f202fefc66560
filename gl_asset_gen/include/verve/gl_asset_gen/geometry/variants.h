// Variants: the per-submesh shader variant (the seed's P9) and the vertex streams it needs.
//
// variant = pbr | normal_map (a normal map is bound) | emissive (an emissive map is bound)
//               | instanced | morph, read from the texture slots with -1 as the "missing map"
// sentinel, exactly as vmesh::derive_variant reads them back. The streams follow the variant:
// tangents only with a normal map, uv0 / uv1 only when a bound slot samples that set, colour
// when the primitive has COLOR_0 and it is not white everywhere (an absent stream draws white);
// position and normal always.
#pragma once

#include <array>
#include <cstdint>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

using Slots = std::array<std::int32_t, vmesh::kTextureSlotCount>;

std::uint32_t variant_bits(const Slots& slots, bool instanced, bool morph);

struct StreamNeeds {
    bool tangent = false;
    bool uv0 = false;
    bool uv1 = false;
};
StreamNeeds stream_needs(const Slots& slots, const vmesh::Material& material);

// Drops the streams `needs` does not ask for, and a colour stream that is (1, 1, 1, 1) everywhere.
void prune_streams(Geometry& g, const StreamNeeds& needs);

}  // namespace verve::gl_asset_gen
