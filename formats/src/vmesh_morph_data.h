// The stored MRPD bytes of a morph atlas (docs/formats/vmesh.md, "Morph atlas" and "Coded morph
// atlas"). Private to formats/: vmesh_write.cpp stores, vmesh_read.cpp loads, validate() checks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "verve/formats/container.h"
#include "verve/formats/error.h"
#include "verve/formats/vmesh.h"

namespace verve::vmesh {

// MRPD's payload: the texels as they are (Rgba16f, Rgba32f), or the steps, block sizes and
// meshopt-coded blocks of Int16Meshopt. Contract: a valid mesh.
std::vector<std::uint8_t> store_morph_data(const Mesh& mesh);

// Reads MRPD into mesh.morph (whose MRPH fields and the submeshes are read): the raw texels, or
// the decoded and dequantised codes. Errors name MRPD and the offset of the offending bytes
// (`mrph_offset`: MRPH's payload, for the header's fields), never reading outside the chunk.
fmt::Result<void> load_morph_data(Mesh& mesh, const fmt::ChunkView& mrpd, std::uint64_t mrph_offset);

// What is wrong with the Int16Meshopt fields of `mesh` (steps, packing, codes, texels that are
// their decoding), or empty; steps and codes must be empty for the other encodings.
std::string morph_coding_problem(const Mesh& mesh);

}  // namespace verve::vmesh
