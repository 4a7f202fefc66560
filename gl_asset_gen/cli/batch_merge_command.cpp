// gl_asset_gen batch-merge: joins the shard reports of a `batch --emit-slurm` job into the summary
// one local `batch --report` writes (see batch_shards.h and docs/scale-out.md).
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "verve/cli.h"
#include "verve/diag/exit_code.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/batch/batch_shards.h"

namespace verve::gl_asset_gen::cli {

int batch_merge_main(int argc, char** argv) {
    CLI::App app{
        "gl_asset_gen batch-merge: joins the shard reports of a job that `gl_asset_gen batch --emit-slurm "
        "DIR`\n"
        "wrote (DIR/reports/*.json, one per array task) into one summary, in batch order, equal to what one\n"
        "local `batch --report` would write but for each asset's seconds. Exit 1 when any asset failed or a\n"
        "report does not belong to its shard, 3 when a shard has no report yet (its task has not finished).",
        "gl_asset_gen batch-merge"};
    app.footer(diag::kExitCodeHelp);
    std::string dir, report;
    app.add_option("dir", dir, "the job directory --emit-slurm wrote")->required();
    app.add_option("--report", report, "write the merged JSON summary here")->required();
    if (const auto parsed = verve::cli::parse(app, argc, argv)) return *parsed;

    const auto merged = merge_shard_reports(dir);
    if (!merged) {
        diag::print(std::cerr, merged.error());
        const std::string& code = merged.error().code;
        if (code == "BatchShardMissing" || code == "IoError") return diag::to_int(diag::ExitCode::Io);
        return diag::to_int(diag::ExitCode::InvalidInput);
    }
    const std::vector<std::uint8_t> bytes(merged->json.begin(), merged->json.end());
    if (auto w = fmt::write_file_atomic(report, bytes); !w) {
        diag::print(std::cerr, diag::error("IoError", report, w.error().message));
        return diag::to_int(diag::ExitCode::Io);
    }
    std::cerr << "gl_asset_gen batch-merge: " << merged->assets << " assets from " << merged->shards << " shards, "
              << merged->assets - merged->failed << " ok, " << merged->failed << " failed\n";
    return merged->failed > 0 ? diag::to_int(diag::ExitCode::InvalidInput) : 0;
}

}  // namespace verve::gl_asset_gen::cli
