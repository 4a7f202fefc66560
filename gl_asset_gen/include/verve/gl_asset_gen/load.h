// Stage 1, load: reads a .gltf (external files, data: URIs) or .glb into a tinygltf model.
//
// Images are not decoded here: their encoded bytes are kept (textures.h decodes the ones a kept
// submesh uses, with OpenImageIO). Nothing is validated beyond what tinygltf needs to parse;
// validate.h is the separate validation pass.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/expected.h"

namespace verve::gl_asset_gen {

struct Document {
    tinygltf::Model model;
    std::string file;                // the input as the user named it (diagnostics never make it absolute)
    bool binary = false;             // .glb container
    std::uint64_t source_bytes = 0;  // the input file plus every external buffer and image it loaded
    // Encoded bytes (PNG, JPEG, ...) of image i, or empty when tinygltf could not load them.
    std::vector<std::vector<std::uint8_t>> image_bytes;
};

struct LoadFailure {
    diag::ExitCode exit = diag::ExitCode::InvalidInput;  // Io when the input file cannot be read
};

// Loads `path`. On failure adds an error diagnostic to `reporter` and returns nullopt with
// `failure` set. tinygltf's warnings become `GltfLoadWarning` warnings.
// Codes: IoError (input unreadable, exit 3), GltfParseError (JSON or GLB structure, exit 1).
std::optional<Document> load(const std::filesystem::path& path, diag::Reporter& reporter,
                             LoadFailure& failure);

// The same from bytes already in memory; `base_dir` resolves relative URIs, `file` names the
// input in diagnostics.
std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
