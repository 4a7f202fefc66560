// What the gen_demo_hdr command does once its flags are parsed: build, print the diagnostics,
// write the .venv atomically, the optional report and source image. main.cpp only parses flags.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "verve/gen_demo_hdr/pipeline.h"

namespace verve::ibl {

struct ToolRequest {
    Options options;
    std::filesystem::path output;                       // the .venv
    std::optional<std::filesystem::path> report;        // --report R.json
    std::optional<std::filesystem::path> write_source;  // --write-source F.exr
    bool quiet = false;                                 // no summary line on stdout
};

// Returns the process exit code (verve::diag::ExitCode). Diagnostics go to `err`, one per line;
// the summary to `out`.
int run_tool(const ToolRequest& request, std::ostream& out, std::ostream& err);

}  // namespace verve::ibl
