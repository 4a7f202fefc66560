// Small but complete models of each format, exercising every chunk and record kind. Used by the
// format tests and to seed the fuzzers.
#pragma once

#include "verve/formats/ltc.h"
#include "verve/formats/venv.h"
#include "verve/formats/vmesh.h"

namespace verve::samples {

// Two nodes (one instanced 3 times, one mirrored), three submeshes: full PBR with normal map
// and tangents, base colour only with u16 indices, and a morphed one; two textures with mips.
vmesh::Mesh sample_mesh();

// sample_mesh() with every stream quantized (vmesh_geometry.h defaults) and, when `meshopt`,
// coded with meshoptimizer's codecs: exercises the VENC chunk and every compact stream format
// (its colours are 16-bit, the others the defaults).
vmesh::Mesh compact_sample_mesh(bool meshopt);

// compact_sample_mesh(true) with its morph atlas coded (1.2, int16-meshopt, position budget 1e-3).
vmesh::Mesh coded_morph_sample_mesh();
// Turns an RGBA16F morph atlas into the RGBA32F one of the same values.
void to_float_morph_atlas(vmesh::Mesh& m);

// sample_mesh() with its textures encoded (1.1): the sRGB one as lossy WebP, level 0 stored and
// the rest regenerated; the other as PNG with every level stored and content "unit vectors".
vmesh::Mesh encoded_texture_sample_mesh();

// encoded_texture_sample_mesh() plus three textures that share data (1.2): texture 2 is texture
// 0's WebP data with a clamping sampler, texture 3 a raw (rgba8) texture and texture 4 its data
// with a mirroring sampler. The base slot of submesh 1 samples texture 2.
vmesh::Mesh shared_texture_sample_mesh();

// compact_sample_mesh(true) plus submesh 2: submesh 1's codes moved by +8 in x (its own
// position_offset), which the writer stores as shared geometry (1.2). Node 0 has 3 submeshes.
vmesh::Mesh shared_geometry_sample_mesh();

// An 8^2 cube with 4 levels, SH and a 4^2 DFG table.
venv::Environment sample_environment();

// A 4 x 4 table with statistics, in the given encoding.
ltc::Tables sample_ltc(ltc::Encoding encoding = ltc::Encoding::Float32);

}  // namespace verve::samples
