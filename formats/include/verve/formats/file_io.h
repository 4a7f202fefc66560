// Whole-file reading and atomic writing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "verve/formats/error.h"

namespace verve::fmt {

// Reads the whole file. Refuses files above `max_bytes` (a guard against unbounded memory when
// a path points at something huge or endless, like /dev/zero) with IoError.
Result<std::vector<std::uint8_t>> read_file(const std::filesystem::path& path,
                                            std::uint64_t max_bytes = std::uint64_t{4} << 30);

// Writes `bytes` to `path` atomically: into a temporary file in the same directory, flushed to
// disk, then renamed over `path`. On any failure the temporary is removed and a previous `path`
// is left untouched, so a reader never sees a partial file.
Result<void> write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

}  // namespace verve::fmt
