// Primitives: one glTF mesh primitive read into a local-space triangle list.
//
// - Modes: TRIANGLES as they are; TRIANGLE_STRIP and TRIANGLE_FAN converted to lists with the
//   spec's vertex order (glTF 2.0 section 3.7.2.1), so every triangle keeps its facing; POINTS and
//   LINES* are skipped with a PrimitiveSkipped warning (vmesh draws triangles only).
// - Non-indexed primitives get the indices 0..n-1.
// - Missing NORMAL: flat normals, as the spec requires (the triangles are unwelded first, each
//   corner gets its triangle's normalize((p1 - p0) x (p2 - p0)); a zero-area triangle gets +Z).
// - Given normals are renormalised (zero length -> +Z); given tangents keep their xyz normalised
//   and w snapped to +-1.
// - Morph targets are read with the vertices (morph.h: read_morph_targets, flat_normal_deltas).
// - Non-finite attribute values are replaced by 0 (a finite, documented result) with one
//   ACCESSOR_INVALID_FLOAT warning per attribute.
// Errors: accessor errors (accessors.h), MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT,
// MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT, ACCESSOR_INDEX_OOB, INVALID_PRIMITIVE_MODE.
#pragma once

#include <optional>

#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

struct PrimitiveStats {
    std::uint64_t flat_normals_generated = 0;  // primitives that had no NORMAL
    std::uint64_t strips_and_fans = 0;         // primitives converted to lists

    PrimitiveStats& operator+=(const PrimitiveStats& o) {
        flat_normals_generated += o.flat_normals_generated;
        strips_and_fans += o.strips_and_fans;
        return *this;
    }
};

// Reads /meshes/<mesh>/primitives/<primitive>. Returns nullopt (inside a successful Expected)
// when the primitive is skipped; warnings go to `reporter`.
Expected<std::optional<Geometry>> read_primitive(const Document& doc, int mesh, int primitive, diag::Reporter& reporter,
                                                 PrimitiveStats& stats);

// Flat normals for `g` (unwelds it first). Exposed for tests.
void generate_flat_normals(Geometry& g);

}  // namespace verve::gl_asset_gen
