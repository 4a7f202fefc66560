// The structure of an OpenEXR file checked against the file's own size before OpenEXR is given it
// (exr.h says why): the headers, the offset tables and part 0's chunk headers, with every size a
// header claims bounded by the bytes that could encode it. OpenEXR sizes its buffers from the
// header alone (the offset table from the data window, a line or tile buffer from the tile size,
// the caller's frame buffer from the data window), so a few hostile bytes could otherwise cost
// gigabytes before any read fails.
//
// The layout (openexr.com, "OpenEXR File Layout"): magic 76 2f 31 01, a version word (2, flags
// 0x200 tiled, 0x400 long names, 0x800 deep, 0x1000 multi-part), the header(s) (attributes: name,
// type, int32 size, value; a 0 byte ends a header, another 0 byte ends a multi-part file's list),
// each part's offset table (one uint64 per chunk), then the chunks ([int32 part,] int32 y or
// int32 tile x, y, level x, y, then int32 stored size and the stored bytes).
//
// What is checked, each refusal with its code and the byte offset of the field at fault:
//  - BadExrHeader: a wrong version word, an attribute that runs past the end or whose size does
//    not suit its type (OpenEXR 3.1 reads fixed-size types, channel lists, previews and string
//    vectors by their own layout, so a misfit would have it read the rest from the wrong place:
//    the fuzzer found such a header making it allocate ~2 GiB for an opaque attribute), a missing required attribute
//    (channels, compression, dataWindow, tiles for tiled parts, type and chunkCount for multi-part files), an inverted
//    data window or one with a coordinate beyond +-2^30, an unknown compression, a channel type or sampling OpenEXR has
//    not.
//  - ExrTooLarge: more than kMaxExrTexels texels; a data window whose pixels need more bytes than
//    the whole file could hold at its compression's largest ratio (exr_max_ratio); a tile above
//    kExrTileAllowance bytes that the file could not hold either; a chunk whose rows or tile need
//    more bytes than its stored size could hold at that ratio.
//  - BadExrChunkCount: a chunkCount attribute other than the count the part's geometry gives.
//  - BadExrOffsets: offset tables that run past the end; an entry of part 0 outside the chunks'
//    area; two chunks that overlap.
//  - BadExrChunk: a chunk of part 0 whose header names another part, row or tile than its table
//    entry, or a negative stored size. TruncatedExr: a chunk whose stored bytes run past the end.
// Deep parts: the headers, tables and the data window's bound (4 bytes a pixel of sample counts)
// are checked; their chunks are not (exr.h declines deep files).
// Together: what OpenEXR and the caller allocate is at most a small multiple of the file's size
// times its compression's ratio (and never more than kMaxExrTexels texels).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "verve/gen_demo_hdr/result.h"

namespace verve::ibl {

inline constexpr std::uint64_t kMaxExrTexels = std::uint64_t(1) << 28;
// Tiles up to this many stored bytes are accepted whatever the file's size: a small image may sit
// in one tile larger than itself (a 64 x 64 tile around 10 x 10 pixels).
inline constexpr std::uint64_t kExrTileAllowance = std::uint64_t(64) << 20;

// Part 0 of a file that passed check_exr_layout.
struct ExrLayout {
    bool tiled = false;
    bool deep = false;
    std::int32_t min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // the data window, inclusive
    std::uint32_t block_rows = 1;                             // rows of a scanline chunk, or the tile height
    std::uint32_t level0_tiles_x = 0;                         // tiles across level 0 (tiled)
    std::vector<std::uint64_t> chunk_offsets;                 // part 0's table (tiled: level 0 first)
};

// The largest ratio of decoded to stored bytes that OpenEXR compression method `compression`
// (0 NONE .. 9 DWAB) can reach, rounded up: RLE 64 (2 bytes make a run of 128), ZIP/ZIPS 1032
// (deflate's limit), PIZ 1024 (its Huffman code's 8-bit runs: 9 bits for 255 halves, ~453, with a
// margin), PXR24 1376 (deflate over 24 of a float's 32 bits), B44/B44A 32 (a flat 4 x 4 block in
// 3 bytes, ~10.7, with a margin), DWAA/DWAB 2^17 (run-length then deflate: 64 x 1032, with a
// margin). Unknown methods: 0.
std::uint64_t exr_max_ratio(int compression);

// Checks `file` (a whole OpenEXR file, magic included) as above. Never reads outside `file`;
// allocates at most part 0's offset table and one entry a chunk of it.
Result<ExrLayout> check_exr_layout(std::span<const std::uint8_t> file);

}  // namespace verve::ibl
