// Batch mode (gl_asset_gen batch): many assets, each compiled exactly as `gl_asset_gen IN -o OUT`
// would, in parallel, one failure never stopping the others; or, with --emit-ninja, the same
// per-asset actions written as a Ninja graph for an existing build engine to run (locally, or on
// many machines through remote execution: docs/scale-out.md). No scheduler of our own beyond one
// TBB parallel loop.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

struct BatchItem {
    std::filesystem::path input;
    std::filesystem::path output;
};

// The assets of `sources` and their outputs under `out_dir`. A source is a .gltf/.glb file, a
// directory (searched recursively for *.gltf and *.glb, in sorted order; each output keeps the
// input's path relative to the directory) or @LIST (a text file naming one source per line,
// relative to the working directory; blank lines and lines starting with '#' are skipped).
// A file's output is out_dir/<name without extension>.vmesh; with `keep_extension`, every output
// keeps the input's extension before .vmesh (scene.gltf -> scene.gltf.vmesh), for libraries that
// hold scene.gltf and scene.glb side by side. Errors (exit 2, command line): BatchNoInput (a
// missing source, or no asset at all), BatchOutputCollision (two assets would write the same
// output: same-named .gltf and .glb, or files named from different directories; the message says
// how to tell them apart).
Expected<std::vector<BatchItem>> plan_batch(const std::vector<std::string>& sources,
                                            const std::filesystem::path& out_dir, bool keep_extension = false);

struct BatchResult {
    diag::ExitCode exit = diag::ExitCode::Ok;
    std::vector<diag::Diagnostic> diagnostics;  // the asset's own, in order
    std::uint64_t input_bytes = 0;              // the input plus every file it read
    std::uint64_t output_bytes = 0;             // 0 when it failed
    double seconds = 0;                         // wall-clock time of this asset
};

// Compiles every item (parallel over items and within each; Options::jobs worker threads, 0:
// every core). Never throws: an exception inside one asset becomes its InternalError (exit 4).
// `on_done(index, result)` is called once per item as it finishes, serialised (for a progress
// bar). Results are in item order, whatever the order of completion.
std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items, const Options& options,
                                   const std::function<void(std::size_t, const BatchResult&)>& on_done);

// The JSON summary (--report): {generator, version, assets, succeeded, failed, results[{input,
// output, status ("ok" | "failed"), exit_code, codes[] (distinct, in order of first report),
// errors, warnings, input_bytes, output_bytes, seconds, diagnostics[{code, severity, pointer,
// message}]}]}, in item order. Deterministic but for `seconds`.
std::string batch_report_json(const std::vector<BatchItem>& items, const std::vector<BatchResult>& results);

// A Ninja file of the per-asset actions: one rule running `tool` with `compile_args` (already
// canonical command-line words) and a depfile, one build statement per item naming the input,
// the external files it references (found by the URI check without loading anything, so a remote
// executor knows every input up front) and the tool itself. Paths are relative to `ninja_dir`
// (the emitted file's directory, where ninja runs). Deterministic: the same items, tool and
// arguments give the same bytes. An asset that cannot be read or whose URIs are refused is still
// emitted, with its input only: running it reports the error, and one bad asset does not stop
// the graph (nor do referenced files that do not exist). Error: NinjaUnrepresentable (a path
// holding a newline, carriage return or NUL).
Expected<std::string> ninja_file(const std::vector<BatchItem>& items, const std::filesystem::path& tool,
                                 const std::vector<std::string>& compile_args, const std::filesystem::path& ninja_dir,
                                 const Options& options);

}  // namespace verve::gl_asset_gen
