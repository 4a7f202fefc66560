// gl_asset_gen batch: many assets in one run, or a Ninja graph of them (see batch.h and
// docs/gl_asset_gen.md, "Batch mode").
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "compile_flags.h"
#include "limits_flags.h"
#include "verve/cli.h"
#include "verve/diag/exit_code.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/batch/batch.h"
#include "verve/gl_asset_gen/batch/batch_shards.h"

namespace verve::gl_asset_gen::cli {
namespace {

namespace fs = std::filesystem;
using diag::ExitCode;

// A one-line progress bar on standard error, redrawn in place (only on a terminal).
class Progress {
  public:
    Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled) { draw(); }
    void done(bool failed) {
        ++done_;
        if (failed) ++failed_;
        draw();
    }
    // Prints `text` above the bar.
    void print(const std::string& text) {
        if (enabled_) std::cerr << "\r\033[K";
        std::cerr << text;
        draw();
    }
    void finish() {
        if (enabled_) std::cerr << "\n";
    }

  private:
    void draw() {
        if (!enabled_) return;
        constexpr std::size_t kWidth = 30;
        const std::size_t filled = total_ == 0 ? kWidth : done_ * kWidth / total_;
        std::cerr << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done_ << "/"
                  << total_ << " assets" << (failed_ > 0 ? ", " + std::to_string(failed_) + " failed" : "")
                  << std::flush;
    }
    std::size_t total_, done_ = 0, failed_ = 0;
    bool enabled_;
};

fs::path self_executable(const char* argv0) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::absolute(argv0) : exe;
}

// The compile options and limits as the words an emitted action repeats; --allow-root made
// absolute, since the actions run in another directory (the Ninja file's, a cluster node's).
std::vector<std::string> action_words(const CompileFlags& compile, const LimitFlags& limits) {
    LimitFlags absolute_roots = limits;
    for (auto& r : absolute_roots.allow_roots) r = fs::absolute(r).lexically_normal().string();
    std::vector<std::string> words = compile_flag_words(compile);
    for (auto& w : limit_flag_words(absolute_roots)) words.push_back(w);
    return words;
}

int emit_slurm(const std::vector<BatchItem>& items, const Options& options, std::vector<std::string> words,
               const std::string& dir, std::size_t shards, const char* argv0) {
    SlurmJob job;
    job.dir = dir;
    job.tool = self_executable(argv0);
    job.workdir = fs::current_path();
    job.flags = std::move(words);
    job.shards = shards;
    const auto written = write_slurm_job(items, options, job);
    if (!written) {
        diag::print(std::cerr, written.error());
        return diag::to_int(written.error().code == "IoError" ? ExitCode::Io : ExitCode::CommandLine);
    }
    std::cerr << "gl_asset_gen batch: " << written->assets << " assets in " << written->shards
              << " shards; submit with: sbatch " << written->script.string() << "\n";
    return 0;
}

}  // namespace

int batch_main(int argc, char** argv) {
    CLI::App app{
        "gl_asset_gen batch: compile many glTF assets, in parallel; one failing asset never stops the "
        "others.\n"
        "Each INPUT is a .gltf/.glb file, a directory (searched recursively; outputs keep the "
        "subdirectories)\n"
        "or @LIST (a file naming one input per line). Exit 1 when any asset failed.\n"
        "A cluster: --emit-slurm DIR writes an sbatch array job of shards (each task runs batch --shard);\n"
        "gl_asset_gen batch-merge DIR then joins the shards' reports.",
        "gl_asset_gen batch"};
    app.footer(diag::kExitCodeHelp);
    std::vector<std::string> sources;
    std::string out_dir, report, emit_ninja, emit_slurm_dir, shard_list;
    std::size_t shards = 16;
    bool keep_extension = false;
    CompileFlags compile;
    LimitFlags limits;
    app.add_option("inputs", sources, "assets, directories or @LIST files");
    app.add_option("--out-dir", out_dir, "where the .vmesh files go (created if needed)");
    app.add_flag("--keep-extension", keep_extension,
                 "name outputs NAME.gltf.vmesh / NAME.glb.vmesh (for a NAME.gltf and NAME.glb side by side)");
    app.add_option("--report", report,
                   "write the JSON summary here (per asset: status, codes, input and output bytes, seconds)");
    app.add_option("--emit-ninja", emit_ninja,
                   "compile nothing: write a Ninja file of the per-asset actions (each with a depfile) to run "
                   "with ninja or any engine that executes Ninja graphs");
    auto* slurm = app.add_option("--emit-slurm", emit_slurm_dir,
                                 "compile nothing: write a Slurm array job to DIR (shard lists, array.sbatch; "
                                 "docs/scale-out.md)");
    app.add_option("--shards", shards, "with --emit-slurm: the most array tasks (default 16)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
        ->needs(slurm);
    auto* shard = app.add_option("--shard", shard_list,
                                 "compile the assets of a shard list that --emit-slurm wrote (INPUT<TAB>OUTPUT "
                                 "lines) instead of INPUTs and --out-dir: what each array task runs");
    shard->excludes(slurm)->excludes("--keep-extension");
    app.get_option("--emit-ninja")->excludes(slurm)->excludes(shard);
    add_compile_flags(app, compile);
    add_limit_flags(app, limits);
    if (const auto parsed = verve::cli::parse(app, argc, argv)) return *parsed;
    Options options;
    apply_compile_flags(compile, options);
    apply_limit_flags(limits, options);

    if (shard_list.empty() && (sources.empty() || out_dir.empty())) {
        diag::print(std::cerr, diag::error("CommandLine", "gl_asset_gen batch",
                                           "INPUT... and --out-dir are required (or --shard LIST)"));
        std::cerr << "Run with --help for more information.\n";
        return diag::to_int(ExitCode::CommandLine);
    }
    if (!shard_list.empty() && (!sources.empty() || !out_dir.empty())) {
        diag::print(std::cerr, diag::error("CommandLine", "gl_asset_gen batch",
                                           "--shard names the inputs and outputs itself: no INPUT or --out-dir"));
        return diag::to_int(ExitCode::CommandLine);
    }
    auto items = shard_list.empty() ? plan_batch(sources, out_dir, keep_extension) : read_shard_list(shard_list);
    if (!items) {
        diag::print(std::cerr, items.error());
        return diag::to_int(ExitCode::CommandLine);
    }

    if (!emit_slurm_dir.empty()) {
        // Each task's --jobs is its allocation (SLURM_CPUS_PER_TASK), added by the script.
        return emit_slurm(*items, options, action_words(compile, limits), emit_slurm_dir, shards, argv[0]);
    }
    if (!emit_ninja.empty()) {
        std::vector<std::string> words = action_words(compile, limits);
        // ninja -j decides how many actions run at once; each action uses one thread.
        words.insert(words.end(), {"--jobs", "1"});
        const fs::path ninja_path(emit_ninja);
        auto text = ninja_file(*items, self_executable(argv[0]), words,
                               ninja_path.has_parent_path() ? ninja_path.parent_path() : fs::path("."), options);
        if (!text) {
            diag::print(std::cerr, text.error());
            return diag::to_int(ExitCode::CommandLine);
        }
        const std::vector<std::uint8_t> bytes(text->begin(), text->end());
        std::error_code ec;
        if (ninja_path.has_parent_path()) fs::create_directories(ninja_path.parent_path(), ec);
        if (auto w = fmt::write_file_atomic(ninja_path, bytes); !w) {
            diag::print(std::cerr, diag::error("IoError", emit_ninja, w.error().message));
            return diag::to_int(ExitCode::Io);
        }
        return 0;
    }

    Progress progress(items->size(), ::isatty(STDERR_FILENO) == 1);
    const auto results = run_batch(*items, options, [&](std::size_t, const BatchResult& r) {
        const bool failed = r.exit != ExitCode::Ok;
        if (failed) {
            std::string text;
            for (const auto& d : r.diagnostics) {
                if (d.severity == diag::Severity::Error) text += diag::format(d) + "\n";
            }
            progress.print(text);
        }
        progress.done(failed);
    });
    progress.finish();

    std::size_t failed = 0;
    for (const auto& r : results) failed += r.exit != ExitCode::Ok ? 1 : 0;
    int exit = failed > 0 ? diag::to_int(ExitCode::InvalidInput) : 0;
    if (!report.empty()) {
        const std::string json = batch_report_json(*items, results);
        const std::vector<std::uint8_t> bytes(json.begin(), json.end());
        if (auto w = fmt::write_file_atomic(report, bytes); !w) {
            diag::print(std::cerr, diag::error("IoError", report, w.error().message));
            if (exit == 0) exit = diag::to_int(ExitCode::Io);
        }
    }
    std::cerr << "gl_asset_gen batch: " << items->size() << " assets, " << items->size() - failed << " ok, " << failed
              << " failed\n";
    return exit;
}

}  // namespace verve::gl_asset_gen::cli
