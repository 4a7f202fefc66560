// gl_asset_gen: the thin command line over verve::gl_asset_gen::run (see docs/gl_asset_gen.md).
#include <malloc.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/compile_flags.h"
#include "cli/limits_flags.h"
#include "cli/validate_command.h"
#include "verve/cli.h"
#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/output/depfile.h"
#include "verve/process_memory.h"

int main(int argc, char** argv) {
    // Freed heap memory stays in the heap for the next stage (or the next asset of a batch) instead
    // of being trimmed back to the kernel, and blocks up to 32 MiB come from the heap instead of an
    // mmap each (setting the trim threshold would otherwise fix glibc's mmap threshold at 128 KiB):
    // a batch of the corpus models at --jobs 2, 158k -> 40k page faults, CPU 7.2 -> 5.3 s,
    // peak RSS 213 -> 249 MB (docs/benchmarks.md). A single compile sets more below.
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    using verve::diag::ExitCode;
    namespace gag = verve::gl_asset_gen;
    // Subcommands, each in its own file (cli/commands.h); without one, compile a single asset.
    if (argc > 1 && std::string_view(argv[1]) == "batch") return gag::cli::batch_main(argc - 1, argv + 1);
    if (argc > 1 && std::string_view(argv[1]) == "batch-merge") return gag::cli::batch_merge_main(argc - 1, argv + 1);
    if (argc > 1 && std::string_view(argv[1]) == "validate") return gag::cli::validate_main(argc - 1, argv + 1);
    // One compile's threads share one heap arena: a TBB worker's freed stream buffers are then
    // reused by the next stage on any thread instead of staying in that worker's own arena (the
    // 2M-triangle grid at 2 threads: 198 -> 172 MB peak RSS, no more CPU). Its allocations are few
    // and large, so the shared arena's lock costs nothing measurable; batch (many compiles at once,
    // many small allocations) keeps glibc's per-thread arenas. Blocks come from that heap (one
    // growth of 1 GiB of address space, so a large block is not mmapped and unmapped on its own),
    // and the heap gets transparent huge pages past its first 1 MiB (a small model's whole heap:
    // its RSS is unchanged): the 2M-triangle grid 106k -> 1.1k page faults, CPU about halved,
    // peak RSS +7%; textured models hold up to ~5 MB more (docs/benchmarks.md).
    verve::prefer_huge_pages({.reserve = std::size_t(1) << 30, .small_pages = std::size_t(1) << 20});

    CLI::App app{
        "gl_asset_gen: compile a glTF 2.0 asset (.gltf or .glb) into a .vmesh for verve.gl.\n"
        "Node transforms are baked into world space, missing tangents are generated (MikkTSpace) where a\n"
        "normal map needs them, textures are decoded and stored with mip chains, and each submesh gets the\n"
        "leanest shader variant (pbr | normal_map | emissive | instanced | morph). Morph targets go into a\n"
        "delta atlas; EXT_mesh_gpu_instancing and meshes used by several nodes become GPU instances."};
    app.footer(verve::diag::kExitCodeHelp);
    std::string input, output, report;
    app.add_option("input", input, "the glTF asset (.gltf with external files or data: URIs, or .glb)")->required();
    app.add_option("-o,--output", output, "the .vmesh to write (atomically: a failure leaves no partial file)")
        ->required();
    app.add_option("--report", report, "also write a JSON report (statistics and every diagnostic) to this file");
    gag::cli::CompileFlags compile;
    gag::cli::add_compile_flags(app, compile);
    std::string depfile;
    app.add_option("--depfile", depfile,
                   "also write a Make/Ninja depfile naming the output and every file read (atomically)");
    gag::cli::LimitFlags limits;
    gag::cli::add_limit_flags(app, limits);
    if (const auto parsed = verve::cli::parse(app, argc, argv)) return *parsed;

    gag::Options options;
    gag::cli::apply_compile_flags(compile, options);
    gag::cli::apply_limit_flags(limits, options);
    verve::diag::Reporter reporter;
    std::optional<std::filesystem::path> report_path;
    if (!report.empty()) report_path = report;
    options.measure_textures = report_path.has_value();  // per-level texture errors in the report
    gag::RunResult result;
    try {
        result = gag::run(input, output, options, report_path, reporter);
    } catch (const std::exception& e) {
        reporter.print(std::cerr);
        verve::cli::print_internal_error(std::cerr, input, e.what());
        return verve::diag::to_int(ExitCode::Internal);
    }
    if (result.exit == ExitCode::Ok && !depfile.empty()) {
        if (auto d = gag::write_depfile(depfile, output, result.files_read,
                                        options.fsync ? verve::fmt::Flush::ToDisk : verve::fmt::Flush::None);
            !d) {
            reporter.add(d.error());
            result.exit = ExitCode::Io;
        }
    }
    reporter.print(std::cerr);
    return verve::diag::to_int(result.exit);
}
