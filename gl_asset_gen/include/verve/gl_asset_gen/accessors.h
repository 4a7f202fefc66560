// Accessors: typed reads of glTF accessors, every layout the spec allows.
//
// Covers every component type (BYTE .. FLOAT), normalized integers (glTF 2.0 section 3.11:
// signed c -> max(c / (2^(b-1) - 1), -1), unsigned c -> c / (2^b - 1)), non-normalized integers
// as KHR_mesh_quantization allows them (converted exactly to float), interleaved buffer views
// (byteStride), matrix column padding, accessors without a buffer view (all zeros) and sparse
// accessors (the sparse values replace the base values at the sparse indices).
//
// Every offset, length and index is checked against the real buffer before it is read; a failure
// is a diagnostic with glTF-Validator's code where one exists and the JSON pointer of the
// property at fault.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"

namespace verve::gl_asset_gen {

struct AccessorData {
    std::uint32_t count = 0;       // elements
    std::uint32_t components = 0;  // per element: 1 (SCALAR), 2, 3, 4 (VEC4 / MAT2), 9 (MAT3), 16 (MAT4)
    std::vector<float> values;     // count * components, element-major, matrices column-major
};

// Number of components of a tinygltf TINYGLTF_TYPE_* value, or 0 when it is not one.
std::uint32_t type_components(int type);
// Byte size of a TINYGLTF_COMPONENT_TYPE_* value, or 0 when it is not one.
std::uint32_t component_size(int component_type);

// Reads accessor `index` as floats. `reference` is the JSON pointer of the property that names
// the accessor (used when `index` is out of range). Codes: UNRESOLVED_REFERENCE,
// INVALID_COMPONENT_TYPE, BUFFER_VIEW_TOO_LONG, ACCESSOR_TOO_LONG, BadByteStride,
// ACCESSOR_SPARSE_INDEX_OOB. Non-finite floats are returned as they are (the caller decides).
Expected<AccessorData> read_accessor(const Document& doc, int index, const std::string& reference);

// Replaces every non-finite value of `data` by 0 and returns how many there were (for the
// caller's warning).
std::uint64_t zero_non_finite(AccessorData& data);

// Reads an index accessor (SCALAR, UNSIGNED_BYTE / SHORT / INT, not normalized) as u32.
// Codes: as read_accessor, plus INVALID_INDEX_ACCESSOR for any other type.
Expected<std::vector<std::uint32_t>> read_indices(const Document& doc, int index, const std::string& reference);

}  // namespace verve::gl_asset_gen
