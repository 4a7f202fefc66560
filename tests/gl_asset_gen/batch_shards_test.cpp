// A batch split into Slurm shards and the shards' reports merged again (batch_shards.h), without
// a cluster: each shard is run here with run_batch, as its array task would.
#include <catch2/catch.hpp>

#include <set>

#include <nlohmann/json.hpp>

#include "buildsys_support.h"
#include "test_gltf.h"
#include "verve/gl_asset_gen/batch/batch_shards.h"

namespace fs = std::filesystem;
using namespace verve::gl_asset_gen;

namespace {

// The report without the one value that varies run to run.
nlohmann::json without_seconds(const std::string& text) {
    auto j = nlohmann::json::parse(text);
    for (auto& r : j["results"]) r.erase("seconds");
    return j;
}

// A library of five assets (two failing) in subdirectories.
std::vector<BatchItem> library(const fs::path& dir) {
    const std::string quad = test::quad_document().dump();
    test::write_text(dir / "lib/a/one.gltf", quad);
    test::write_text(dir / "lib/a/two.gltf", test::quad_document({{"translation", {1, 2, 3}}}).dump());
    test::write_text(dir / "lib/b/one.gltf", quad);
    test::write_text(dir / "lib/b/broken.gltf", "{ not json");
    auto escape = test::quad_document();
    escape["buffers"][0]["uri"] = "../../outside.bin";
    test::write_text(dir / "lib/c/escape.gltf", escape.dump());
    auto items = plan_batch({(dir / "lib").string()}, dir / "out");
    REQUIRE(items);
    REQUIRE(items->size() == 5);
    return *items;
}

// Runs every shard as its task would: batch --shard shards/N.list --report reports/N.json.
void run_shards(const fs::path& job) {
    for (const auto& entry : fs::directory_iterator(job / "shards")) {
        const auto items = read_shard_list(entry.path());
        REQUIRE(items);
        const auto results = run_batch(
            *items,
            [] {
                Options o;
                o.jobs = 1;
                return o;
            }(),
            nullptr);
        test::write_text(job / "reports" / entry.path().filename().replace_extension(".json"),
                         batch_report_json(*items, results));
    }
}

}  // namespace

TEST_CASE("shards: every item once, balanced by weight, in batch order, deterministic", "[batch][shards]") {
    const std::vector<std::uint64_t> weights{5, 100, 1, 1, 50, 50, 2, 3};
    const auto shards = split_shards(weights, 3);
    REQUIRE(shards.size() == 3);
    CHECK(shards == split_shards(weights, 3));
    std::multiset<std::size_t> seen;
    std::vector<std::uint64_t> load;
    for (const auto& s : shards) {
        CHECK(std::is_sorted(s.begin(), s.end()));
        std::uint64_t sum = 0;
        for (const std::size_t i : s) {
            seen.insert(i);
            sum += weights[i];
        }
        load.push_back(sum);
    }
    CHECK(seen == std::multiset<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7});
    // Longest-processing-time first: the heaviest item alone, the two 50s apart.
    CHECK(shards[0] == std::vector<std::size_t>{1});
    CHECK(load[1] <= 62);
    CHECK(load[2] <= 62);
    CHECK(split_shards(weights, 100).size() == weights.size());  // never an empty task
    CHECK(split_shards({}, 4).size() == 1);
}

TEST_CASE("shards: lists round-trip, and paths a list or #SBATCH line cannot hold are refused", "[batch][shards]") {
    const fs::path dir = test::fresh_dir("shards_lists");
    const std::vector<BatchItem> items{{"lib/a b.gltf", "out/a b.vmesh"}, {"lib/c.glb", "out/c.vmesh"}};
    const auto text = shard_list_text(items, {1, 0});
    REQUIRE(text);
    CHECK(*text == "lib/c.glb\tout/c.vmesh\nlib/a b.gltf\tout/a b.vmesh\n");
    test::write_text(dir / "s.list", *text);
    const auto back = read_shard_list(dir / "s.list");
    REQUIRE(back);
    REQUIRE(back->size() == 2);
    CHECK((*back)[1].input == "lib/a b.gltf");
    CHECK((*back)[1].output == "out/a b.vmesh");

    const auto tab = shard_list_text({{"lib/a\tb.gltf", "out/x.vmesh"}}, {0});
    REQUIRE_FALSE(tab);
    CHECK(tab.error().code == "BatchShardUnrepresentable");
    test::write_text(dir / "bad.list", "lib/c.glb\tout/c.vmesh\nno-tab-here\n");
    const auto bad = read_shard_list(dir / "bad.list");
    REQUIRE_FALSE(bad);
    CHECK(bad.error().code == "BatchShardList");
    CHECK(bad.error().file.find("bad.list:2") != std::string::npos);
    CHECK_FALSE(read_shard_list(dir / "missing.list"));

    SlurmJob job;
    job.dir = dir / "job with space";
    job.tool = "/opt/verve/bin/gl_asset_gen";
    job.workdir = dir;
    const auto refused = write_slurm_job(items, Options{}, job);
    REQUIRE_FALSE(refused);
    CHECK(refused.error().code == "BatchShardUnrepresentable");
}

TEST_CASE("shards: the merged shard reports equal one local batch's report but for seconds", "[batch][shards]") {
    const fs::path dir = test::fresh_dir("shards_merge");
    const auto items = library(dir);
    const std::string local = batch_report_json(items, run_batch(
                                                           items,
                                                           [] {
                                                               Options o;
                                                               o.jobs = 2;
                                                               return o;
                                                           }(),
                                                           nullptr));

    SlurmJob job;
    job.dir = dir / "job";
    job.tool = "/opt/verve/bin/gl_asset_gen";
    job.workdir = dir;
    job.flags = {"--max-texture-size", "1024"};
    job.shards = 3;
    const auto written = write_slurm_job(items, Options{}, job);
    REQUIRE(written);
    CHECK(written->assets == 5);
    CHECK(written->shards == 3);
    const std::string script = test::read_text(written->script);
    CHECK(script.find("#SBATCH --array=0-2\n") != std::string::npos);
    CHECK(script.find("#SBATCH --requeue\n") != std::string::npos);
    CHECK(script.find("#SBATCH --chdir=" + dir.string() + "\n") != std::string::npos);
    CHECK(script.find("'/opt/verve/bin/gl_asset_gen' batch --shard '" + (dir / "job").string() +
                      "/shards/'\"$shard.list\" --report") != std::string::npos);
    CHECK(script.find(" '--max-texture-size' '1024' --jobs \"${SLURM_CPUS_PER_TASK:-1}\"") != std::string::npos);
    CHECK(script.find("scontrol requeue \"$SLURM_JOB_ID\"") != std::string::npos);

    // Before any task has run, the merge names the first shard without a report.
    const auto early = merge_shard_reports(dir / "job");
    REQUIRE_FALSE(early);
    CHECK(early.error().code == "BatchShardMissing");
    CHECK(early.error().file.find("reports/0000.json") != std::string::npos);

    fs::remove_all(dir / "out");
    run_shards(dir / "job");
    const auto merged = merge_shard_reports(dir / "job");
    REQUIRE(merged);
    CHECK(merged->assets == 5);
    CHECK(merged->failed == 2);
    CHECK(merged->shards == 3);
    CHECK(without_seconds(merged->json) == without_seconds(local));
    // Byte for byte once the seconds agree: the same layout, key order and totals.
    auto a = nlohmann::ordered_json::parse(merged->json), b = nlohmann::ordered_json::parse(local);
    for (auto* doc : {&a, &b}) {
        for (auto& r : (*doc)["results"]) r["seconds"] = 0;
    }
    CHECK(a.dump(2) == b.dump(2));

    // A report that belongs to another shard is refused, and so is one from another version.
    fs::copy_file(dir / "job/reports/0001.json", dir / "job/reports/0002.json", fs::copy_options::overwrite_existing);
    const auto swapped = merge_shard_reports(dir / "job");
    REQUIRE_FALSE(swapped);
    CHECK(swapped.error().code == "BatchShardMismatch");
    run_shards(dir / "job");
    auto other = nlohmann::ordered_json::parse(test::read_text(dir / "job/reports/0001.json"));
    other["version"] = "0.0.0-other";
    test::write_text(dir / "job/reports/0001.json", other.dump(2));
    const auto versions = merge_shard_reports(dir / "job");
    REQUIRE_FALSE(versions);
    CHECK(versions.error().code == "BatchShardMismatch");

    // Emitting again starts a fresh job: no report of the previous one survives.
    job.shards = 2;
    REQUIRE(write_slurm_job(items, Options{}, job));
    CHECK(fs::is_empty(dir / "job/reports"));
    std::size_t lists = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "job/shards")) ++lists;
    CHECK(lists == 2);
}
