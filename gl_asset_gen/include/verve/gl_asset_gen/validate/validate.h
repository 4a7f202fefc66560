// The validation pass: everything gl_asset_gen relies on is checked before any compilation, and
// every problem found is reported (not just the first).
//
// Two layers, one catalogue (glTF-Validator's codes and severities, docs/gl_asset_gen.md):
//   validate_bytes / validate_file (output/validation_report.h): the validator (`gl_asset_gen
//     validate`): the GLB container,
//     JSON, schema and types, extension declarations, references, the node graph, mesh
//     primitives, buffer views and accessors, URIs and data URIs, image content, and every
//     accessor's data (bounds, NaN/Inf, index range, unit normals and rotations, ...), also on the
//     data Draco and meshopt decode to and on EXT_mesh_gpu_instancing accessors. It writes
//     glTF-Validator's JSON report.
//   compilation runs the same passes (validate_for_compile before parsing, validate_model_data
//     on the loaded and decoded model) and stops on any Error but those tolerance_reason()
//     names (reported as warnings; --strict refuses them too). Its diagnostics keep three of the
//     project's older codes, mapped one-to-one by compile_code():
//       BadTexIndex        = UNRESOLVED_REFERENCE of a textureInfo index, texture source or sampler
//       MissingTexCoord    = MESH_PRIMITIVE_TOO_FEW_TEXCOORDS
//       NonFiniteTransform = VALUE_NOT_IN_RANGE in a node's matrix, translation, rotation or scale
//
// validate(doc) adds the checks that are about gl_asset_gen rather than glTF (exit 1 unless said):
//   UNSUPPORTED_EXTENSION an extension in extensionsRequired that gl_asset_gen cannot honour
//   UnsupportedTexCoord   a material samples TEXCOORD_n with n > 1 (vmesh keeps uv0 and uv1)
//   IoError               an external image file could not be read (exit 3)
// and, for models that did not come through load(), the structural checks again (BadTexIndex,
// UNRESOLVED_REFERENCE, NODE_LOOP, NODE_PARENT_OVERRIDE, NonFiniteTransform, MissingTexCoord).
// Warnings: UNSUPPORTED_EXTENSION for an unknown extension in extensionsUsed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "verve/diag/diagnostics.h"
#include "verve/gl_asset_gen/document.h"

namespace verve::gl_asset_gen {

// Extensions whose content gl_asset_gen compiles.
bool extension_supported(std::string_view name);

// Before parsing, on the raw JSON text (a .gltf file, or the JSON chunk of a .glb): the checks the
// parser cannot be trusted with. extensionsRequired, so an asset that needs an unsupported
// extension fails with UNSUPPORTED_EXTENSION rather than with whatever the parser trips over
// first (Draco and meshopt are supported: decompress.h decodes them after parsing); and the buffer views of
// images (BUFFER_VIEW_TOO_LONG), which tinygltf reads without a bounds check. Returns false when
// it reported an error. Malformed JSON is left for the parser to report. `root` (optional)
// receives the parsed JSON, so the loader reads it without parsing the text again.
bool preflight(const std::vector<std::uint8_t>& file_bytes, const std::string& file, diag::Reporter& reporter,
               nlohmann::json* root = nullptr, bool strict = false);

// Adds every problem of `doc` to `reporter` (validate_structure, then validate_model_data).
void validate(const Document& doc, diag::Reporter& reporter, bool strict = false);
// validate()'s checks of the parsed model that read no accessor data: extensions, textures,
// materials (BadTexIndex), nodes, meshes (MissingTexCoord). Compilation runs them first, then
// validate_model_data beside the compilation itself (compile.cpp).
void validate_structure(const Document& doc, diag::Reporter& reporter);

inline constexpr const char* kValidatorVersion = "1.0";

// Every code the validator can report (its catalogue).
std::vector<std::string_view> validator_codes();

// The code compilation reports for a validator diagnostic (see the mapping above).
std::string compile_code(const diag::Diagnostic& d);

// Validator Errors compilation tolerates (reports as warnings under the same code, the message
// saying why and ending with kToleratedMarker) because they change nothing it reads; with
// --strict they stay Errors. The set (docs/gl_asset_gen.md, "Tolerated validator Errors"):
//   everywhere: the declared bounds (MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS,
//     ACCESSOR_MIN_MISMATCH, ACCESSOR_MAX_MISMATCH, ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND,
//     ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND: bounds are computed from the data), UNDECLARED_EXTENSION,
//     UNUSED_EXTENSION_REQUIRED, ACCESSOR_WEIGHTS_NON_NORMALIZED (weights are divided by their
//     sum), NODE_MATRIX_NON_TRS (the matrix is baked as it is), BUFFER_VIEW_TARGET_OVERRIDE
//     (target is never read), MESH_PRIMITIVE_NO_TANGENT_SPACE (tangents are generated), the
//     animation-data codes (animations are not compiled);
//   by place: EMPTY_ENTITY of an array read as "none" (a node's children, a scene's nodes, a
//     top-level collection, extensionsUsed / extensionsRequired, a mesh's primitives, a
//     primitive's targets); any Error in a camera or an animation; NON_OBJECT_EXTRAS outside
//     meshes; any Error inside an extension object gl_asset_gen does not compile.
// tolerance_reason: why `d` (a validator Error) is tolerated, nullptr when it is not.
const char* tolerance_reason(const diag::Diagnostic& d);
// Whether `code` is tolerated wherever it occurs (the first group above).
bool compile_tolerates(std::string_view code);
// Compilation's policy applied to one validator Error: tolerated (and not `strict`) -> a warning;
// otherwise it keeps Error severity under compile_code(). Returns whether it is still an Error.
bool to_compile_diagnostic(diag::Diagnostic& d, bool strict);
// The words every tolerated Error's message carries (the report lists them among its warnings).
inline constexpr const char* kToleratedMarker = "a glTF-Validator Error, tolerated";

// Compilation's first pass, before parsing: the validator's structural passes (no external
// files, no data); every Error goes to `reporter` under compile_code() (a warning when
// compile_tolerates() it). False when an error did. `root` (optional) receives the parsed JSON
// (null when it did not parse).
bool validate_for_compile(const std::vector<std::uint8_t>& file_bytes, const std::string& file,
                          diag::Reporter& reporter, nlohmann::json* root = nullptr, bool strict = false);

// Compilation's data pass on the loaded (and decoded) model: the validator's data checks over
// every accessor; Errors go to `reporter` (through to_compile_diagnostic).
void validate_model_data(const Document& doc, diag::Reporter& reporter, bool strict = false);

}  // namespace verve::gl_asset_gen
