// The coded morph atlas of .vmesh 1.1 (docs/formats/vmesh.md, "Coded morph atlas", MRPH encoding
// 3, `int16-meshopt`): each delta component stored as a 16-bit code times a step of its target
// record (one step for positions, one for normals, one for tangents), the codes of each morphed
// submesh coded with meshoptimizer's vertex codec; decoded, the atlas is RGBA32F texels of
// float32(code) * step, exactly (the product of a 16-bit integer and a float32 is exact in double,
// so a JavaScript decoder's Math.fround(q * step) agrees bit for bit).
//
// Deterministic (no threads, no global state): the same bytes whatever a caller's thread count.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "verve/formats/vmesh.h"

namespace verve::vmesh {

// The largest error the coding may make on one delta, against its float32 value.
struct MorphBudget {
    double position = 0;         // Euclidean, in world units (gl_asset_gen: 1e-4 of the scene diagonal)
    double normal_degrees = 1;   // angle between normalize(n + d) and normalize(n + stored d), n the base normal
    double tangent_degrees = 2;  // the same with the base tangent's xyz
    // Per target record, the largest factor by which the runtime stretches an atlas unit into
    // world units (the instance matrices' norm for instanced submeshes, whose deltas stay in mesh
    // space); the record's position budget is `position / scale`. Empty: 1 for every record.
    std::vector<double> record_scale;
};

// What the coding of one target record made, over every submesh using it.
struct MorphTargetError {
    double position = 0;        // largest Euclidean error of a position delta (world units)
    double normal_degrees = 0;  // largest angle error of a morphed normal at weight 1
    double tangent_degrees = 0;
    std::array<std::uint32_t, 3>
        bits{};  // significant bits of the position, normal, tangent codes (sign included; 0: all zero)
};

// Quantizes the Rgba32f atlas of `mesh` (the float deltas; the submeshes' float normal and tangent
// streams are the bases the angles are measured from; the morphed submeshes packed back to back
// from texel 0, as gl_asset_gen packs them) into Int16Meshopt, and returns each target record's
// errors. Position codes are rounded toward zero (a stored delta never overshoots its float
// value, so bounds computed from the float deltas hold every stored shape) with the step
// budget / sqrt(3); normal and tangent codes are rounded to nearest with the largest step of the
// sequence 2 sin(budget) / sqrt(3) * 2^(-i/2) whose measured error meets the budget.
// std::nullopt, with `mesh` unchanged, when some target cannot meet the budget with codes in
// -32767..32767 (deltas far beyond the budget's scale): the caller keeps the float atlas.
std::optional<std::vector<MorphTargetError>> quantize_morph_atlas(Mesh& mesh, const MorphBudget& budget);

// Fills mesh.morph.texels from its steps and codes (what read() does for Int16Meshopt).
// Contract: the codes cover the canonical packing of mesh.submeshes.
void dequantize_morph_atlas(Mesh& mesh);

// The texels of the morphed submeshes packed back to back (sum of target count * vertex count *
// texels per vertex), the range Int16Meshopt codes.
std::uint64_t packed_morph_texels(const std::vector<Submesh>& submeshes);

// Delta k (0 position, 1 normal, 2 tangent) of vertex v in the submesh's target t, as the
// runtime samples it, whatever the encoding. Contract: a valid mesh and indices in range.
std::array<float, 3> morph_delta(const MorphAtlas& atlas, const Submesh& s, std::size_t t, std::size_t v,
                                 std::size_t k);

}  // namespace verve::vmesh
