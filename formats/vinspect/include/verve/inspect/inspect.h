// vinspect's library: summaries and JSON dumps of .vmesh, .venv and ltc.bin files.
// The JSON keys are a contract (issue "Foundation", docs/vinspect.md): add keys, never rename.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "verve/formats/error.h"

namespace verve::inspect {

enum class FileKind { Vmesh, Venv, Ltc, Unknown };
// From the magic; Unknown when it is none of ours (or the file is shorter than 4 bytes).
FileKind detect(std::span<const std::uint8_t> file);
const char* kind_name(FileKind kind);  // "vmesh", "venv", "ltc", "unknown"

struct Options {
    bool data = false;  // add the arrays: vertex streams and indices, LTC tables, cube faces
};

using Json = nlohmann::ordered_json;

// Parses and validates `file` (any of the three formats) and describes it as JSON.
fmt::Result<Json> to_json(std::span<const std::uint8_t> file, const Options& options = {});

// A short human-readable summary of `file`.
fmt::Result<std::string> summary(std::span<const std::uint8_t> file);

// Only parses and validates: ok() when the file is a valid file of one of our formats.
fmt::Result<void> verify(std::span<const std::uint8_t> file);

}  // namespace verve::inspect
