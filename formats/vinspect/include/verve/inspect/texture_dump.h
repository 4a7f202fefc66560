// vinspect --textures DIR: every stored texture level of a .vmesh, decoded, as PNG files.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "verve/formats/error.h"

namespace verve::inspect {

struct NamedFile {
    std::string name;  // "t<texture>_l<level>.png"
    std::vector<std::uint8_t> bytes;
};

// Parses and validates `file` (a .vmesh) and encodes each level of each texture, as the reader
// decodes it (stored levels decoded, the others regenerated), as an RGBA or RGB PNG of the texels
// as stored (no colour conversion). A file without textures gives an empty list.
fmt::Result<std::vector<NamedFile>> texture_levels_png(std::span<const std::uint8_t> file);

}  // namespace verve::inspect
