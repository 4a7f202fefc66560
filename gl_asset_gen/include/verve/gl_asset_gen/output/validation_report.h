// The validator's report (`gl_asset_gen validate`): every check of validate/ on one .gltf or .glb,
// the data checks again on what Draco and meshopt data decode to (through load/, hence its place
// above it), and glTF-Validator's JSON report of the findings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "verve/diag/diagnostics.h"

namespace verve::gl_asset_gen {

struct ValidateOptions {
    std::vector<std::string> ignore;  // codes left out of the report (and of the exit status)
    std::size_t max_issues = 0;       // messages kept in the report (0: all); `truncated` says so
    bool read_external = true;        // read external buffers and images (relative URIs only)
    bool decode_compressed = true;    // decode Draco / meshopt data and check it
    bool aggregate = true;            // fold the 11th and later messages of one code into one
};

// One message of the report. Repeated issues are aggregated: after the first 10 of a code, one
// message carries the count of the rest and their first pointers.
struct ReportedIssue {
    diag::Diagnostic diagnostic;
    std::size_t count = 1;
    std::vector<std::string> more_pointers;
};

// What `gl_asset_gen validate` reports (glTF-Validator's report schema).
struct ValidationReport {
    std::string uri;                                             // the file name, no directories
    std::string mime_type;                                       // model/gltf+json or model/gltf-binary
    std::size_t errors = 0, warnings = 0, infos = 0, hints = 0;  // every issue, before aggregation
    bool truncated = false;
    std::vector<ReportedIssue> issues;
    std::string info_json = "{}";       // the report's "info" object
    std::size_t decoded_accessors = 0;  // accessors checked on their Draco / meshopt-decoded data
};

// Validates a .gltf or .glb held in memory. `name` names it in diagnostics and decides .glb by its
// extension when the magic is absent; relative URIs resolve against `base_dir` (never outside it).
// Thread-safe; never throws on bad input.
ValidationReport validate_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                const std::filesystem::path& base_dir, const ValidateOptions& options);
// The same for a file; nullopt after an IoError in `reporter` when it cannot be read.
std::optional<ValidationReport> validate_file(const std::filesystem::path& path, const ValidateOptions& options,
                                              diag::Reporter& reporter);
// glTF-Validator's JSON report (uri, mimeType, validatorVersion, issues, info), 4-space indented.
std::string validation_report_json(const ValidationReport& report);

}  // namespace verve::gl_asset_gen
