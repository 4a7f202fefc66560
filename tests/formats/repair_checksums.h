// Test helper: recomputes every checksum of a (possibly corrupted) container in place, so that a
// test or fuzzer gets past the checksums and exercises the structural and semantic checks behind
// them. Entries whose range lies outside the file are left alone.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/formats/container.h"

namespace verve::samples {

inline void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint64_t get_u64(const std::vector<std::uint8_t>& b, std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{b[at + i]} << (8 * i);
    return v;
}

inline void repair_checksums(std::vector<std::uint8_t>& b) {
    using namespace verve::fmt;
    if (b.size() < kHeaderSize) return;
    const std::uint32_t count = b[8] | (b[9] << 8) | (b[10] << 16) | (std::uint32_t{b[11]} << 24);
    if (count > kMaxChunks || b.size() < kHeaderSize + std::size_t{count} * kDirectoryEntrySize) return;
    for (std::uint32_t i = 0; i < count; ++i) {
        const std::size_t e = kHeaderSize + std::size_t{i} * kDirectoryEntrySize;
        const std::uint64_t offset = get_u64(b, e + 8), size = get_u64(b, e + 16);
        if (offset > b.size() || size > b.size() - offset) continue;
        put_u64(b, e + 24, checksum(std::span(b).subspan(offset, size)));
    }
    std::vector<std::uint8_t> directory(b.begin(), b.begin() + 24);
    directory.insert(directory.end(), b.begin() + kHeaderSize,
                     b.begin() + kHeaderSize + std::size_t{count} * kDirectoryEntrySize);
    put_u64(b, 24, checksum(directory));
}

}  // namespace verve::samples
