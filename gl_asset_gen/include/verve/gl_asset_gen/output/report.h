// The JSON report of one compilation (--report): deterministic, no timestamps, no absolute paths.
#pragma once

#include <string>

#include "verve/diag/diagnostics.h"
#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/output/compile.h"

namespace verve::gl_asset_gen {

// {"input", "output", "exit_code", "stats" {...}, "textures" {source_bytes, stored_bytes, ...},
//  "diagnostics" [{code, severity, pointer, message}], "unsupported_extensions" [...]}.
// `input` and `output` are the file names without their directories.
std::string report_json(const std::string& input, const std::string& output, diag::ExitCode exit,
                        const CompileStats& stats, const diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
