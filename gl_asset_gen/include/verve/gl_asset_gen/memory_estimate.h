// Untrusted glTF, part 2: the peak memory of a compilation, estimated before anything is decoded,
// so that --max-memory refuses an asset (error MemoryLimit, exit 1) instead of letting it exhaust
// the machine. Two checks, each before the allocation it guards:
//
//   before parsing   the input file, every buffer's declared byteLength and every external image
//                    file's size: what loading will hold. (A declared byteLength is checked against
//                    the real size by the loader; a file is never read past the limit.)
//   after loading    the loaded bytes, plus images decoded at their header dimensions, plus
//                    geometry at its accessor counts, before any image or accessor is decoded.
//
// The model (deliberately an over-estimate; docs/gl_asset_gen.md compares it with measured peaks):
//   loaded    = 2 x input file (bytes and parsed JSON) + buffers + encoded images
//   images    = 64 bytes per texel of every image a texture samples, once per texture (decoded
//               float RGBA from the image module, its copy, the working copy, the resampled level
//               and the 8-bit mips)
//   geometry  = per primitive, V = max(vertices, indices when NORMAL is absent), I = indices
//               (or V): 3 x (V x max(72, attribute bytes) + morph target bytes + 4 I) for reading,
//               welding and ordering, plus 2 x (V x 72 + 4 I) per node placing the mesh (the baked
//               copy and its serialised output)
// Images that are neither PNG nor JPEG count 0: they are refused before decoding anyway.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "verve/gl_asset_gen/load.h"

namespace verve::gl_asset_gen {

struct MemoryEstimate {
    std::uint64_t loaded = 0;
    std::uint64_t images = 0;
    std::uint64_t geometry = 0;
    std::uint64_t total() const { return loaded + images + geometry; }
};

// Width and height read from a PNG (IHDR) or JPEG (SOFn) header, without decoding; nullopt for
// other or truncated bytes.
std::optional<std::pair<std::uint32_t, std::uint32_t>> image_dimensions(std::span<const std::uint8_t> bytes);

// The estimate for a loaded document (nothing decoded yet); `input_bytes` is the .gltf/.glb size.
MemoryEstimate estimate_memory(const Document& doc, std::uint64_t input_bytes);

// "N bytes (loaded A + images B + geometry C)" for diagnostics.
std::string describe(const MemoryEstimate& e);

}  // namespace verve::gl_asset_gen
