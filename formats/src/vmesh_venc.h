// The VENC chunk and the stored form of each submesh's streams (docs/formats/vmesh.md, "Compact
// geometry"). Private to formats/: vmesh_write.cpp stores, vmesh_read.cpp loads.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "verve/formats/bytes.h"
#include "verve/formats/container.h"
#include "verve/formats/error.h"
#include "verve/formats/vmesh.h"

namespace verve::vmesh {

// What one submesh puts in VTXD (per present stream) and INDX: plain or meshopt-coded bytes.
struct StoredSubmesh {
    std::array<std::vector<std::uint8_t>, kAttributeCount> streams;  // empty for absent streams
    std::vector<std::uint8_t> indices;
};

// The stored bytes of each submesh as its geometry encoding says (the writer's side): one
// meshopt coding per stream and index buffer, in parallel (TBB; gl_asset_gen's --jobs limits it),
// the same bytes on any number of threads.
std::vector<StoredSubmesh> store_submeshes(const std::vector<Submesh>& submeshes);

// The byte offset of position_offset (f32[3]) in a VENC record: the one field a submesh that
// shares another's geometry (1.2) may differ in.
inline constexpr std::size_t kPositionOffsetField = 56;

// One VENC record (kGeometryRecordSize bytes) for `s` and its stored bytes.
void write_geometry_record(fmt::ByteWriter& w, const Submesh& s, const StoredSubmesh& stored);

// A VENC record as read: the encoding (without packed bytes) and the stored sizes it declares.
struct GeometryRecord {
    GeometryEncoding encoding;
    std::array<std::uint32_t, kAttributeCount> coded_sizes{};
    std::uint32_t index_coded_size = 0;
};

// Parses the record of submesh `index` at file offset `at`; checks the fields against the
// submesh's present streams (a format the attribute takes, canonical transforms and sizes).
fmt::Result<GeometryRecord> read_geometry_record(fmt::ByteReader& r, std::uint64_t at, std::size_t index,
                                                 const std::array<bool, kAttributeCount>& present);

// Bytes the stream (or the indices) of a submesh takes in VTXD (INDX), as its record declares.
std::uint64_t stored_stream_bytes(const GeometryRecord& g, Attribute a, std::uint32_t vertex_count);
std::uint64_t stored_index_bytes(const GeometryRecord& g, std::uint32_t index_count, std::uint32_t index_size);

// Loads stream `a` of submesh `index` from its stored bytes (`stored` at absolute file offset
// `at`, inside chunk VTXD): decodes meshopt, keeps the packed bytes, dequantises. A coding that
// does not decode is a BadValue error naming the chunk, the submesh, the stream and the offset.
fmt::Result<void> load_stream(Submesh& s, std::size_t index, Attribute a, const GeometryRecord& g,
                              std::span<const std::uint8_t> stored, std::uint64_t at);
// The same for the indices (chunk INDX).
fmt::Result<void> load_indices(Submesh& s, std::size_t index, const GeometryRecord& g, std::uint32_t index_count,
                               std::span<const std::uint8_t> stored, std::uint64_t at);

}  // namespace verve::vmesh

namespace verve::vmesh {

// What is wrong with the geometry encoding of `s` (formats the attributes take, packed sizes,
// declared bits, canonical transforms), or empty. validate() reports it at the submesh.
// `source`: the submesh whose stored geometry `s` shares (1.2), whose packed bytes, when they are
// the same buffer, were checked with it; null: check every stream.
std::string geometry_problem(const Submesh& s, const Submesh* source = nullptr);

}  // namespace verve::vmesh
