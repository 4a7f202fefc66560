// Load: reads a .gltf (external files, data: URIs) or .glb into a tinygltf model.
//
// Images are not decoded here: their encoded bytes are kept (textures.h decodes the ones a kept
// submesh uses, with OpenImageIO). Nothing is validated beyond what tinygltf needs to parse;
// validate.h is the separate validation pass. Untrusted input is contained here, before tinygltf
// sees the file: every buffer and image URI is checked (sandbox.h: codes UriScheme, UriAbsolute,
// UriEscapesRoot, UriNotAFile, UriInvalid, DataUriTooLong), tinygltf reads files only through
// sandboxed callbacks, and the estimated peak memory is checked against Options::max_memory
// before loading and again before decoding (memory_estimate.h: code MemoryLimit).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

struct LoadFailure {
    diag::ExitCode exit = diag::ExitCode::InvalidInput;  // Io when the input file cannot be read
};

// Loads `path` under the limits of `options` (allowed_roots, max_memory, max_data_uri). On
// failure adds an error diagnostic to `reporter` and returns nullopt with `failure` set.
// tinygltf's warnings become `GltfLoadWarning` warnings. Codes: IoError (input unreadable,
// exit 3), GltfParseError (JSON or GLB structure, exit 1), the URI and memory codes above (exit 1).
std::optional<Document> load(const std::filesystem::path& path, const Options& options, diag::Reporter& reporter,
                             LoadFailure& failure);
// The same with the default Options.
std::optional<Document> load(const std::filesystem::path& path, diag::Reporter& reporter, LoadFailure& failure);

// The external files (buffers and images) the asset at `path` names, as the loader would open
// them, sorted, after the URI check and without reading them: for build graphs that declare every
// input of an action up front (batch --emit-ninja). nullopt, with errors in `reporter`, when the
// input cannot be read or a URI is refused. JSON that does not parse names no file.
std::optional<std::vector<std::string>> referenced_files(const std::filesystem::path& path, const Options& options,
                                                         diag::Reporter& reporter);

// The same from bytes already in memory; `base_dir` resolves relative URIs (and is the directory
// they must stay in), `file` names the input in diagnostics. Reads no file but the external
// buffers and images the URI check accepted.
std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, const Options& options,
                                         diag::Reporter& reporter);
std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
