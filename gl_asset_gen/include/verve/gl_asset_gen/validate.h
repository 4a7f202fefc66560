// The validation pass: everything gl_asset_gen relies on is checked here, after parsing and before
// any compilation, and every problem found is reported (not just the first).
//
// Errors (exit 1):
//   BadTexIndex           a texture, image (texture.source) or sampler index out of range, e.g.
//                         /materials/2/normalTexture/index is 7, but the asset has 3 textures
//   UNSUPPORTED_EXTENSION an extension in extensionsRequired that gl_asset_gen cannot honour
//   UNRESOLVED_REFERENCE  a node, mesh, material or scene index out of range
//   NODE_LOOP, NODE_PARENT_OVERRIDE  the node graph is not a forest
//   NonFiniteTransform    a node matrix, translation, rotation or scale holds NaN or infinity
//   MissingTexCoord       a material samples TEXCOORD_n that a primitive using it lacks
//   UnsupportedTexCoord   a material samples TEXCOORD_n with n > 1 (vmesh keeps uv0 and uv1)
//   IoError               an external image file could not be read (exit 3)
// Warnings: UNSUPPORTED_EXTENSION for an unknown extension in extensionsUsed, NODE_MATRIX_TRS.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/gl_asset_gen/load.h"

namespace verve::gl_asset_gen {

// Extensions whose content gl_asset_gen compiles.
bool extension_supported(std::string_view name);

// Before parsing, on the raw JSON text (a .gltf file, or the JSON chunk of a .glb): the checks the
// parser cannot be trusted with. extensionsRequired, so an asset that needs an unsupported
// extension fails with UNSUPPORTED_EXTENSION rather than with whatever the parser trips over
// first (Draco and meshopt are supported: decompress.h decodes them after parsing); and the buffer views of
// images (BUFFER_VIEW_TOO_LONG), which tinygltf reads without a bounds check. Returns false when
// it reported an error. Malformed JSON is left for the parser to report.
bool preflight(const std::vector<std::uint8_t>& file_bytes, const std::string& file,
               diag::Reporter& reporter);

// Adds every problem of `doc` to `reporter`.
void validate(const Document& doc, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
