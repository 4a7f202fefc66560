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

// Whether write_file_atomic waits for the data to reach the disk before renaming it into place.
// Renaming alone is atomic for every reader and for a killed process; only a power loss or a
// kernel crash can then leave an empty or partial file, which build systems (like compilers,
// which do not flush either) recover from by rebuilding. Flushing costs milliseconds per file on
// an idle disk and far more on a busy one.
enum class Flush { None, ToDisk };

// Writes `bytes` to `path` atomically: into a temporary file in the same directory (flushed to
// disk with Flush::ToDisk), then renamed over `path`. On any failure the temporary is removed and
// a previous `path` is left untouched, so a reader never sees a partial file.
Result<void> write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                               Flush flush = Flush::None);

}  // namespace verve::fmt
