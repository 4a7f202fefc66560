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
//   images    = per texture, per texel of its source image 4 bytes (decoded RGBA8) or 32 (16-bit
//               PNG and CMYK JPEG: OpenImageIO's float RGBA and its copy), plus 20 bytes per texel
//               of the stored texture (after --max-texture-size: level 0, the float level 1, the
//               8-bit chain, encoder buffers, measured levels); the downscale streams rows, so no
//               float copy of the source is made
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

#include "verve/gl_asset_gen/document.h"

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

// The estimate for a loaded document (nothing decoded yet); `input_bytes` is the .gltf/.glb size,
// `max_texture_size` Options::max_texture_size (0: none), the stored size of large images.
MemoryEstimate estimate_memory(const Document& doc, std::uint64_t input_bytes, std::uint32_t max_texture_size = 0);

// "N bytes (loaded A + images B + geometry C)" for diagnostics.
std::string describe(const MemoryEstimate& e);

}  // namespace verve::gl_asset_gen
