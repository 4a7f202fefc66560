// Decompress: KHR_draco_mesh_compression, EXT_meshopt_compression and
// KHR_meshopt_compression decoded right after parsing, into plain buffers, buffer views and
// accessors. Everything after it (validate, the primitive reader, the morph atlas, instancing)
// sees an ordinary glTF and runs its ordinary checks on the decoded data: index range,
// NaN/Inf, counts against the accessors.
//
// Two steps, because tinygltf cannot parse every compressed asset as it is:
//   prepare_compressed (before parsing) rewrites the JSON where tinygltf would fail: a meshopt
//     fallback buffer (one marked "fallback": true, or a buffer without a uri that is not the
//     GLB's BIN chunk) is never loaded (it becomes a 3-byte data: URI, emptied after parsing),
//     and a Draco index accessor without a bufferView gets a temporary one (tinygltf insists on
//     it). Assets without these extensions are not touched (one substring search).
//   decompress (after parsing) undoes those fixups and decodes:
//     meshopt: every buffer view with the extension is decoded with meshoptimizer
//       (meshopt_decodeVertexBuffer for ATTRIBUTES, then the filter OCTAHEDRAL, QUATERNION or
//       EXPONENTIAL; meshopt_decodeIndexBuffer for TRIANGLES; meshopt_decodeIndexSequence for
//       INDICES) into a new buffer, and the view is pointed at it (its accessors are unchanged).
//       A fallback buffer's own bytes, when it has any, are never used.
//     Draco: every primitive with the extension is decoded with the Draco library; the glTF
//       attribute named in extension.attributes takes the Draco attribute of that unique id
//       (the extension's mapping), converted to the accessor's componentType, and the indices
//       accessor takes the decoded faces; each gets a new tightly packed buffer view.
//
// Hostile data: every offset, length and count is checked before anything is allocated or read;
// a decoded view may not be larger than 256 bytes per compressed byte (more than either codec
// can produce) nor 2 GiB. Errors (exit 1):
//   MeshoptDecodeFailed  the stream does not decode, is truncated, or its parameters break the
//                        extension's rules (/bufferViews/N/extensions/<name>; the message names
//                        the accessors that read the view)
//   MeshoptUnsupported   KHR_meshopt_compression's attribute codec version 1 or COLOR filter:
//                        Debian 12's meshoptimizer 0.18 decodes version 0 and the three
//                        EXT filters only
//   DracoDecodeFailed    the stream does not decode, or is not a triangle mesh
//                        (/meshes/M/primitives/P/extensions/KHR_draco_mesh_compression; the
//                        message names the accessors)
//   DracoAttributeMissing   an attribute id of extension.attributes is not in the stream
//   DracoCountMismatch   the decoded count (points, or faces * 3) differs from the accessor's
//                        count, or the components from its type (/accessors/N)
// plus UNRESOLVED_REFERENCE / BUFFER_VIEW_TOO_LONG for compressed data outside its buffer.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/gl_asset_gen/document.h"

namespace verve::gl_asset_gen {

// What prepare_compressed changed, for decompress to undo.
struct ParserFixups {
    std::vector<std::uint8_t> bytes;       // the rewritten file to parse; empty when unchanged
    std::vector<int> placeholder_buffers;  // buffers not loaded (meshopt fallbacks)
    std::vector<int> viewless_accessors;   // accessors given the temporary buffer view
    int temporary_view = -1;               // appended last to bufferViews, removed after parsing
};

// Before parsing `file_bytes` (a .gltf or a .glb). Returns nullopt only after reporting an error;
// JSON it cannot read is left unchanged for the parser to report.
std::optional<ParserFixups> prepare_compressed(const std::vector<std::uint8_t>& file_bytes, const std::string& file,
                                               diag::Reporter& reporter);

// After parsing: undoes `fixups`, then decodes every compressed view and primitive of `doc`.
// Returns false when it reported an error.
bool decompress(Document& doc, const ParserFixups& fixups, diag::Reporter& reporter);

// The two decoders, exposed for the tests and the fuzzer. `placeholder[b]` says buffer b was not
// loaded. decode_meshopt runs first (a Draco stream could live in a meshopt-compressed view).
bool decode_meshopt(Document& doc, const std::vector<bool>& placeholder, diag::Reporter& reporter);
bool decode_draco(Document& doc, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
