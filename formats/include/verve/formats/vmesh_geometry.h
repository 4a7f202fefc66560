// Compact geometry of .vmesh 1.1 (docs/formats/vmesh.md, "Compact geometry"): quantization of a
// submesh's float streams into the normalized integer attributes of vmesh::StreamFormat, their
// dequantisation, and the largest error each encoding makes against the float source.
//
// Every function here is deterministic (no threads, no global state), so a compiler that calls it
// per submesh in parallel writes the same bytes whatever its thread count.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "verve/formats/vmesh.h"

namespace verve::vmesh {

// The bits and error budgets quantize_geometry aims at. A bit count of 0 lets it choose, per
// submesh, the fewest bits whose worst-case error stays within the budget.
struct QuantizeOptions {
    std::uint32_t position_bits = 0;  // 0 (auto) or 8..16
    double position_budget = 1e-4;    // largest position error, as a fraction of the scene diagonal
    std::uint32_t normal_bits = 8;    // 8 or 16 (Oct8, Oct16)
    std::uint32_t tangent_bits = 8;   // 8 or 16
    std::uint32_t uv_bits = 0;        // 0 (auto) or 8..16
    double uv_budget_texels = 0.25;   // largest uv error, in texels of the largest texture sampling the set
    std::uint32_t color_bits = 8;     // 8 or 16 (Unorm8, Unorm16)
};

// What quantize_geometry needs to know about the rest of the file.
struct QuantizeContext {
    double scene_diagonal = 0;                 // of every position of the file, in its units
    std::array<std::uint32_t, 2> uv_texels{};  // largest edge of a texture sampled through uv0 / uv1; 0: none
};

// The encoding of one stream and its largest error against the float source: world units for
// positions, degrees for normals and tangents (xyz; the tangent sign is always kept exactly), uv
// units for uvs, colour units (0..1) for colours. 0 for Float32 streams and absent ones.
struct StreamError {
    StreamFormat format = StreamFormat::Float32;
    std::uint32_t bits = 32;
    double max_error = 0;
    bool present = false;
};
using GeometryErrors = std::array<StreamError, kAttributeCount>;

// Quantizes the float streams of `s` into `s.geometry` (formats, bits, transforms and packed
// bytes; `meshopt` is left as it is) and returns each stream's encoding and largest error. The
// float streams are left untouched. A stream whose range the budget cannot meet with 16 bits (uvs
// tiling far outside [0, 1] on a large texture; colours outside [0, 1]) stays Float32.
// Options outside their ranges are a programmer error (the CLI rejects them first).
GeometryErrors quantize_geometry(Submesh& s, const QuantizeOptions& options, const QuantizeContext& context);

// One stream of quantize_geometry: writes only that stream's fields of `s.geometry` (its format,
// bits, packed bytes and, for positions and uvs, its transform), so that different streams of
// one submesh may be quantized concurrently. An absent stream gives a default StreamError.
StreamError quantize_stream(Submesh& s, Attribute a, const QuantizeOptions& options, const QuantizeContext& context);

// The inverse: fills s.attributes from s.geometry.packed for every non-Float32 stream (what
// read() does). Positions and uvs as offset + scale * q / 65535, octahedral vectors decoded and
// normalised, tangent w = +-1 from the sign component, colours q / (2^n - 1).
void dequantize_geometry(Submesh& s);
// The same for stream `a` only (nothing for a Float32 stream).
void dequantize_stream(Submesh& s, Attribute a);

// Octahedral map of a unit vector (Cigolle et al. 2014, "A Survey of Efficient Representations
// for Independent Unit Vectors", JCGT 3(2)), quantized to snorm with `max_q` = 127 or 32767. The
// encoder keeps the nearest code unless its direction is off by more than 100 / max_q degrees,
// then the closest of the four neighbouring grid points (the survey's "precise" variant): 8 bits
// stay within 0.8 degrees, and neighbouring vertices keep the smooth codes meshopt compresses.
std::array<std::int32_t, 2> oct_encode(std::span<const float, 3> n, std::int32_t max_q);
std::array<float, 3> oct_decode(std::int32_t x, std::int32_t y, std::int32_t max_q);

// Angle in degrees between two (not necessarily unit) vectors; 0 when either is zero.
double angle_degrees(std::span<const float, 3> a, std::span<const float, 3> b);

}  // namespace verve::vmesh
