// The ltc_fit command: options, the command line and the run behind the thin main.
//
//   ltc_fit -o ltc.bin [--size N] [--jobs N] [--report R.json] [--half]
//           [--samples N] [--max-evals N] [--report-samples N] [--min-alpha A]
//           [--measure ltc.bin|TABLES.f32]
//
// --measure skips the fit: it reads another program's tables (e.g. the published ones, for the
// benchmark's comparison) and writes them as ltc.bin with the same report, so that both tables
// are measured by the same reference integrals. An ltc.bin's format errors are reported with
// their own code and byte offset (Truncated, BadChecksum, ...).
//
// Exit codes (verve/diag/exit_code.h): 0 ok, 1 invalid input, 2 command line, 3 I/O error,
// 4 internal error (a table that fails validation: a bug).
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "verve/diag/exit_code.h"
#include "verve/ltc_fit/cell_stats.h"
#include "verve/ltc_fit/fit_table.h"

namespace verve::ltc_fit {

struct Options {
    std::filesystem::path output;
    std::optional<std::filesystem::path> report;
    bool half = false;
    TableSettings table;  // size, jobs, clamps, fit settings
    StatsSettings stats;  // the report's reference integrals (jobs is taken from table.jobs)
    // Instead of fitting, read the tables from this file: an ltc.bin (told by its magic, VLTC) of
    // N x N tables, or raw little-endian float32, table 1 then table 2, N * N texels of 4 values
    // each (index a + N * t), in ltc.bin's layouts (ltc1 = m00, m20, m02, m22 of M^-1 / m11;
    // ltc2.x = magnitude, ltc2.y = Fresnel; ltc2.z and .w are ignored: the form factor channel is
    // recomputed), exactly 32 N^2 bytes.
    std::optional<std::filesystem::path> measure;
};

// Fits the tables, writes `output` atomically (and the report, when asked). Prints one summary
// line to `out` and diagnostics to `err`.
diag::ExitCode run(const Options& options, std::ostream& out, std::ostream& err);

// Parses the command line (argv[0] is the program name) and runs. --help prints the usage
// and the exit-code table and returns Ok.
int main_with_args(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace verve::ltc_fit
