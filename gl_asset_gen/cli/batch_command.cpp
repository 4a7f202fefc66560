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
#include "verve/gl_asset_gen/batch.h"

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

}  // namespace

int batch_main(int argc, char** argv) {
    CLI::App app{
        "gl_asset_gen batch: compile many glTF assets, in parallel; one failing asset never stops the others.\n"
        "Each INPUT is a .gltf/.glb file, a directory (searched recursively; outputs keep the subdirectories)\n"
        "or @LIST (a file naming one input per line). Exit 1 when any asset failed.",
        "gl_asset_gen batch"};
    app.footer(diag::kExitCodeHelp);
    std::vector<std::string> sources;
    std::string out_dir, report, emit_ninja;
    CompileFlags compile;
    LimitFlags limits;
    app.add_option("inputs", sources, "assets, directories or @LIST files")->required();
    app.add_option("--out-dir", out_dir, "where the .vmesh files go (created if needed)")->required();
    app.add_option("--report", report,
                   "write the JSON summary here (per asset: status, codes, input and output bytes, seconds)");
    app.add_option("--emit-ninja", emit_ninja,
                   "compile nothing: write a Ninja file of the per-asset actions (each with a depfile) to run "
                   "with ninja or any engine that executes Ninja graphs");
    add_compile_flags(app, compile);
    add_limit_flags(app, limits);
    if (const auto parsed = verve::cli::parse(app, argc, argv)) return *parsed;
    Options options;
    apply_compile_flags(compile, options);
    apply_limit_flags(limits, options);

    auto items = plan_batch(sources, out_dir);
    if (!items) {
        std::cerr << diag::format(items.error()) << "\n";
        return diag::to_int(ExitCode::CommandLine);
    }

    if (!emit_ninja.empty()) {
        LimitFlags absolute_roots = limits;  // the actions run in the Ninja file's directory
        for (auto& r : absolute_roots.allow_roots) r = fs::absolute(r).lexically_normal().string();
        std::vector<std::string> words = compile_flag_words(compile);
        for (auto& w : limit_flag_words(absolute_roots)) words.push_back(w);
        // ninja -j decides how many actions run at once; each action uses one thread.
        words.insert(words.end(), {"--jobs", "1"});
        const fs::path ninja_path(emit_ninja);
        auto text = ninja_file(*items, self_executable(argv[0]), words,
                               ninja_path.has_parent_path() ? ninja_path.parent_path() : fs::path("."), options);
        if (!text) {
            std::cerr << diag::format(text.error()) << "\n";
            return diag::to_int(ExitCode::CommandLine);
        }
        const std::vector<std::uint8_t> bytes(text->begin(), text->end());
        std::error_code ec;
        if (ninja_path.has_parent_path()) fs::create_directories(ninja_path.parent_path(), ec);
        if (auto w = fmt::write_file_atomic(ninja_path, bytes); !w) {
            std::cerr << emit_ninja << ": error[IoError]: " << w.error().message << "\n";
            return diag::to_int(ExitCode::Io);
        }
        return 0;
    }

    Progress progress(items->size(), ::isatty(STDERR_FILENO) == 1);
    const auto results = run_batch(*items, options, limits.jobs, [&](std::size_t, const BatchResult& r) {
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
            std::cerr << report << ": error[IoError]: " << w.error().message << "\n";
            if (exit == 0) exit = diag::to_int(ExitCode::Io);
        }
    }
    std::cerr << "gl_asset_gen batch: " << items->size() << " assets, " << items->size() - failed << " ok, "
              << failed << " failed\n";
    return exit;
}

}  // namespace verve::gl_asset_gen::cli
