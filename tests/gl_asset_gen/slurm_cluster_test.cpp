// A library converted by a real Slurm cluster (scripts/scale/slurm-demo: munge, slurmctld and
// slurmd on 127.0.0.1, started and stopped by the script), one task killed mid-asset and requeued,
// checked here once more against the report and gl_asset_gen compiling single assets.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "buildsys_support.h"
#include "scale_library.h"

namespace fs = std::filesystem;
using namespace verve::gl_asset_gen;

TEST_CASE("slurm: an array job converts a library exactly as one local batch, a killed task requeued",
          "[scale][slurm]") {
    const fs::path dir = test::fresh_dir("slurm_cluster");
    const std::size_t assets = test::write_scale_library(dir / "lib", true);
    std::string log;
    const std::string demo = (fs::path(VERVE_SOURCE_DIR) / "scripts/scale/slurm-demo").string();
    const int status =
        test::shell("GL_ASSET_GEN=" + test::quote(GL_ASSET_GEN_EXE) + " SHARDS=3 " + test::quote(demo) + " " +
                        test::quote((dir / "lib").string()) + " " + test::quote((dir / "out").string()),
                    &log);
    INFO(log);
    REQUIRE(status == 0);
    CHECK(log.find("killed shard 0's gl_asset_gen") != std::string::npos);
    CHECK(log.find("OUT_DIR holds no partial file") != std::string::npos);
    CHECK(log.find("outputs byte-identical, report equal but for seconds") != std::string::npos);

    // Independently of the script's comparison: every asset is in the merged report, the refused one
    // failed for its URI, every other output has the size reported, and two of them (a textured one,
    // and the heavy one the killed task was inside) equal a single `gl_asset_gen IN -o OUT`.
    const auto report = nlohmann::json::parse(test::read_text(dir / "out/report.json"));
    CHECK(report["assets"] == assets);
    CHECK(report["failed"] == 1);
    std::size_t compared = 0;
    for (const auto& r : report["results"]) {
        const fs::path input = r["input"].get<std::string>(), output = r["output"].get<std::string>();
        if (input.filename() == "escape.gltf") {
            CHECK(r["codes"] == nlohmann::json::array({"UriEscapesRoot"}));
            CHECK_FALSE(fs::exists(output));
            continue;
        }
        REQUIRE(r["status"] == "ok");
        CHECK(fs::file_size(output) == r["output_bytes"].get<std::uint64_t>());
        if (input.filename() != "grid.gltf" && input.filename() != "mixed_materials.gltf") continue;
        const fs::path single = dir / "single.vmesh";
        REQUIRE(test::shell(test::quote(GL_ASSET_GEN_EXE) + " " + test::quote(input.string()) + " -o " +
                            test::quote(single.string())) == 0);
        CHECK(test::read_bytes(single) == test::read_bytes(output));
        ++compared;
    }
    CHECK(compared == 2);
    // Nothing of this cluster is left running: the script stops it even when a check fails.
    const std::string marker = "Slurm cluster on 127.0.0.1 (";
    const auto at = log.find(marker);
    REQUIRE(at != std::string::npos);
    const std::string cluster = log.substr(at + marker.size(), log.find(')', at) - at - marker.size());
    REQUIRE(cluster.size() > 1);
    // "[/]tmp/...": the regex matches the daemons' command lines, not the shell running pgrep.
    CHECK(test::shell("pgrep -f " + test::quote("[" + cluster.substr(0, 1) + "]" + cluster.substr(1))) != 0);
}
