// The chunked container shared by .vmesh, .venv and ltc.bin (docs/formats/container.md).
//
//   header (32 bytes) | chunk directory (32 bytes per chunk) | chunks, each 16-byte aligned
//
// The layout is canonical: chunks follow the directory in directory order, each at the next
// 16-byte boundary, every padding byte is zero and the file ends at the 16-byte boundary after the
// last chunk. A reader therefore accepts exactly the bytes a writer produces for the same content,
// which makes write -> read -> write byte-identical and turns any corruption into an error: the
// directory (header + table) and every chunk payload carry an xxh64 checksum.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "verve/formats/error.h"

namespace verve::fmt {

inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::size_t kDirectoryEntrySize = 32;
inline constexpr std::size_t kChunkAlignment = 16;
inline constexpr std::uint32_t kMaxChunks = 64;

// A four-character chunk or file tag, e.g. "NODE".
using FourCC = std::array<char, 4>;
constexpr FourCC fourcc(const char (&s)[5]) {
    return {s[0], s[1], s[2], s[3]};
}
std::string fourcc_string(const FourCC& tag);

struct FormatVersion {
    std::uint16_t major = 0;
    std::uint16_t minor = 0;
};

// One chunk of a parsed container: a view into the caller's file bytes.
struct ChunkView {
    FourCC type{};
    std::uint64_t offset = 0;  // absolute offset of the payload in the file
    std::span<const std::uint8_t> payload;
};

struct ParsedContainer {
    FormatVersion version;
    std::vector<ChunkView> chunks;  // in file order; types are unique

    // The chunk of that type, or nullptr.
    const ChunkView* find(const FourCC& type) const;
};

// Builds a container in memory. Chunks are written in the order they are added.
class ContainerWriter {
  public:
    ContainerWriter(FourCC magic, FormatVersion version) : magic_(magic), version_(version) {}
    // Adds a chunk; `type` must be unique within the file.
    void add(FourCC type, std::vector<std::uint8_t> payload);
    // The complete file.
    std::vector<std::uint8_t> finish() const;

  private:
    FourCC magic_;
    FormatVersion version_;
    std::vector<std::pair<FourCC, std::vector<std::uint8_t>>> chunks_;
};

// Parses and verifies the container structure of `file` (the whole file, not a prefix):
// magic, a major version equal to `supported_major`, the directory checksum, canonical layout,
// zero padding, chunk checksums, unique chunk types and the exact file size. The payload views
// point into `file`, which must outlive the result.
Result<ParsedContainer> parse_container(std::span<const std::uint8_t> file, FourCC magic,
                                        std::uint16_t supported_major);

// xxh64 (seed 0) of `data`: the checksum used throughout the container.
std::uint64_t checksum(std::span<const std::uint8_t> data);

// Rounds `n` up to the next multiple of 16.
constexpr std::uint64_t align16(std::uint64_t n) {
    return (n + 15) & ~std::uint64_t{15};
}

}  // namespace verve::fmt
