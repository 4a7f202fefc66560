// A batch split into shards for a cluster's array job (gl_asset_gen batch --emit-slurm), the
// shard lists each array task compiles (batch --shard LIST), and the merge of the tasks' reports
// into the summary one local `batch --report` writes (gl_asset_gen batch-merge). Slurm schedules,
// retries and places the tasks; nothing here talks to it beyond writing the sbatch script.
// docs/scale-out.md shows a run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "verve/gl_asset_gen/batch/batch.h"
#include "verve/gl_asset_gen/expected.h"

namespace verve::gl_asset_gen {

// Distributes items over at most `shards` shards (fewer when there are fewer items; at least
// one), balancing `weights` (one per item, e.g. the bytes an asset reads): heaviest item first
// onto the lightest shard, ties to the lower index. Each shard lists its item indices in batch
// order. Deterministic: the same weights give the same shards.
std::vector<std::vector<std::size_t>> split_shards(const std::vector<std::uint64_t>& weights, std::size_t shards);

// A shard list: one line "INPUT<TAB>OUTPUT" per item, paths exactly as the batch planned them
// (relative ones resolve against the directory the job runs in). Error BatchShardUnrepresentable
// for a path holding a tab, newline, carriage return or NUL.
Expected<std::string> shard_list_text(const std::vector<BatchItem>& items, const std::vector<std::size_t>& indices);

// Reads a shard list. Errors: BatchShardList (unreadable, a line without exactly one tab, an
// empty path, or no line at all; file:line in the message).
Expected<std::vector<BatchItem>> read_shard_list(const std::filesystem::path& file);

struct SlurmJob {
    std::filesystem::path dir;       // where the job's files go (absolute or relative to cwd)
    std::filesystem::path tool;      // the gl_asset_gen every task runs (made absolute)
    std::filesystem::path workdir;   // the tasks' working directory (the batch's current directory)
    std::vector<std::string> flags;  // compile options and limits, as command-line words
    std::size_t shards = 16;         // the most array tasks
    unsigned max_requeues = 3;       // how often a killed task is requeued before it counts as failed
};

// What write_slurm_job wrote.
struct SlurmJobSummary {
    std::size_t assets = 0;
    std::size_t shards = 0;
    std::filesystem::path script;  // DIR/array.sbatch
};

// Writes, atomically, into job.dir: shards/NNNN.list (the shards, balanced by the bytes each
// asset reads: its input and the files its URIs name), assets.list (every item in batch order,
// "SHARD<TAB>INPUT<TAB>OUTPUT", what batch-merge orders by), array.sbatch (the array job: task i
// runs `batch --shard shards/i.list --report reports/i.json` with job.flags in job.workdir; an
// asset that fails is a result, not a failed task; a task killed by a signal requeues itself up
// to max_requeues times; Slurm also requeues on node failure and preemption: --requeue), and the
// empty folders reports/ and logs/. Shard lists and reports a previous job left in DIR are removed
// first, so a stale report can never be merged. Errors: BatchShardUnrepresentable (a path the
// script or a list cannot hold: whitespace, quotes, '%' or '\' in DIR or the working directory;
// see shard_list_text), IoError.
Expected<SlurmJobSummary> write_slurm_job(const std::vector<BatchItem>& items, const Options& options,
                                          const SlurmJob& job);

// The merged summary of a Slurm job's shard reports.
struct MergedReport {
    std::string json;  // byte-identical to batch_report_json of the whole batch, but for `seconds`
    std::size_t assets = 0;
    std::size_t failed = 0;
    std::size_t shards = 0;
};

// Joins DIR/reports/NNNN.json into one summary in assets.list order. Every shard's report must
// exist (BatchShardMissing: that task has not finished, or failed: see logs/) and list exactly its
// shard's items, in order, written by the same generator version as the others
// (BatchShardMismatch; also for a report that is not a batch report). BatchShardList: assets.list
// unreadable or malformed.
Expected<MergedReport> merge_shard_reports(const std::filesystem::path& job_dir);

}  // namespace verve::gl_asset_gen
