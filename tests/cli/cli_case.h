// One CLI golden case (tests/cli/cases/NAME.json) and how it runs. A case file:
//
//   {
//     "command": "{gl_asset_gen} validate --json bad.gltf",   // one shell command line
//     "files": {"bad.gltf": {"asset": ...}, "x.txt": "text"},   // optional: files written first
//                                                         // (a JSON value as JSON, a string as text)
//     "before": ["{ltc_fit} --size 8 -o ltc.bin"],           // optional: commands that must exit 0
//     "damage": [{"file": "ltc.bin", "offset": 200, "xor": 1},   // optional: flip bits of a byte,
//                {"file": "ltc.bin", "size": 100}],             // or truncate a file
//     "exit": 1,                                             // expected exit code
//     "stdout": ["line", ...], "stderr": ["line", ...],      // expected output, normalised
//     "files_after": ["ltc.bin", ...],                       // the scratch directory afterwards
//     "tolerance": 1e-5                                      // optional: numbers on stdout compared
//   }                                                        // within this relative tolerance
//
// Placeholders: {gl_asset_gen} {gen_demo_hdr} {ltc_fit} {vinspect} {vpreview} (the tools, from
// CMake's target paths) and {source} (the source tree, for sample-inputs/). Commands run in a fresh
// scratch directory, so the files a case makes are named relatively and print as such.
//
// Normalisation of what a command prints, so that goldens hold on every machine: the tools' paths,
// the source tree, the scratch directory and the build tree become their placeholders ({tmp},
// {build}); durations ("12.5 ms", "0.31 s") become "<time>", the temporary names of atomic writes
// ("x.vmesh.tmp.4048.2406187048") "x.vmesh.tmp.<id>"; trailing
// spaces and carriage returns are dropped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace verve::cli_test {

struct Result {
    std::string command;  // as run, placeholders substituted
    int exit = -1;
    std::vector<std::string> stdout_lines, stderr_lines;
    std::vector<std::string> files_after;  // every file in the scratch directory, sorted
};

struct Case {
    std::string command;
    std::vector<std::pair<std::string, std::string>> files;
    std::vector<std::string> before;
    struct Damage {
        std::string file;
        std::int64_t offset = -1, size = -1;
        int xor_mask = 0;
    };
    std::vector<Damage> damage;
    int exit = 0;
    std::vector<std::string> stdout_lines, stderr_lines, files_after;
    double tolerance = 0;  // relative tolerance of the numbers on stdout's lines (0: exact text)

    // Rewrites the case file with `result` as the expected exit code and output (regenerate mode),
    // keeping the other keys as they were.
    void write_expected(const std::filesystem::path& file, const Result& result) const;
};

// Reads a case file; throws std::runtime_error naming the file on a malformed one.
Case load_case(const std::filesystem::path& file);

// Whether every tool the case file's commands name is built in this tree.
bool tools_built(const std::filesystem::path& file);

// Prepares the scratch directory (build/cli_tests/NAME), runs the case's commands and returns
// what the last one printed, normalised. A "before" command that fails is a failed test (REQUIRE).
Result run_case(const Case& c, const std::string& name);

// The normalisation described above, of one stream's whole text, split into lines.
std::vector<std::string> normalise(const std::string& text, const std::filesystem::path& scratch);

}  // namespace verve::cli_test
