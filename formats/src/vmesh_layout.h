// Chunk tags and the canonical placement of the blob chunks of .vmesh (docs/formats/vmesh.md).
// Shared by the writer and the reader, which recomputes every offset and rejects any other.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "chunk_rules.h"
#include "verve/formats/vmesh.h"

namespace verve::vmesh {

inline constexpr fmt::FourCC kProv = fmt::fourcc("PROV"), kStrs = fmt::fourcc("STRS"), kNode = fmt::fourcc("NODE"),
                             kSubm = fmt::fourcc("SUBM"), kMatl = fmt::fourcc("MATL"), kTexr = fmt::fourcc("TEXR"),
                             kTexd = fmt::fourcc("TEXD"), kVtxd = fmt::fourcc("VTXD"), kIndx = fmt::fourcc("INDX"),
                             kMrph = fmt::fourcc("MRPH"), kMrpd = fmt::fourcc("MRPD"), kInst = fmt::fourcc("INST"),
                             kVenc = fmt::fourcc("VENC");  // 1.1: per-submesh geometry encodings

inline constexpr std::array<fmt::ChunkRule, 13> kRules{{
    {kProv, true},
    {kStrs, true},
    {kNode, true},
    {kSubm, true},
    {kVenc, false},
    {kMatl, true},
    {kTexr, false},
    {kTexd, false},
    {kVtxd, true},
    {kIndx, true},
    {kMrph, false},
    {kMrpd, false},
    {kInst, false},
}};

inline constexpr std::uint32_t kAbsent = 0xffffffffu;  // attribute offset of an absent stream

// Byte offsets of each submesh's streams in VTXD (kAbsent when absent) and indices in INDX,
// each starting at a 16-byte boundary, submeshes in order, attributes in enum order.
struct BlobLayout {
    std::vector<std::array<std::uint32_t, kAttributeCount>> attribute_offsets;
    std::vector<std::uint32_t> index_offsets;
    std::uint64_t vertex_bytes = 0;
    std::uint64_t index_bytes = 0;
};

// What one submesh stores: which streams, and the bytes each stream and its indices take (plain
// or meshopt-coded, as its VENC record says).
struct SubmeshShape {
    std::array<bool, kAttributeCount> present{};
    std::array<std::uint64_t, kAttributeCount> stream_bytes{};
    std::uint64_t index_bytes = 0;
    // 1.2 shared geometry: the earlier submesh whose stored streams and indices this one uses
    // (it stores none; its offsets are the source's), else -1.
    std::int64_t geometry_source = -1;
};
BlobLayout layout_blobs(const std::vector<SubmeshShape>& shapes);

// Offsets of a texture's mips in TEXD: the first at `start` (16-aligned), each next at the next
// 16-byte boundary. Returns the end of the last mip.
std::uint64_t layout_mips(std::uint64_t start, std::uint32_t width, std::uint32_t height, std::uint32_t mip_count,
                          std::vector<std::uint64_t>* offsets);

}  // namespace verve::vmesh
