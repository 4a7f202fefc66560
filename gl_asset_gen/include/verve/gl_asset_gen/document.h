// The document every stage works on: a glTF asset as load() read it (load/load.h), with the bytes
// and the file names that tinygltf's model does not keep. Its own header, below every stage, so
// that a stage needs the type without depending on the loader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace verve::gl_asset_gen {

struct Document {
    tinygltf::Model model;
    std::string file;                // the input as the user named it (diagnostics never make it absolute)
    bool binary = false;             // .glb container
    std::uint64_t source_bytes = 0;  // the input file plus every external buffer and image it loaded
    // Encoded bytes (PNG, JPEG, ...) of image i, or empty when tinygltf could not load them.
    std::vector<std::vector<std::uint8_t>> image_bytes;
    // Every file the document was read from, in order: the input itself (as named), then each
    // external buffer and image (as opened, lexically normalised). What a depfile lists.
    std::vector<std::string> files_read;
};

}  // namespace verve::gl_asset_gen
