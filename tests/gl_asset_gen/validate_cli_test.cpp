// `gl_asset_gen validate` as a process: exit codes (0 no Error, 1 an Error, 2 command line,
// 3 unreadable input), --json on standard output, --ignore, --max-issues, and compilation still
// working beside the subcommand.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.h"
#include "scratch_dir.h"
#include "test_gltf.h"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
    return verve::test_support::scratch_dir("validate_cli_test");
}

// Standard output only (into *out): --json's document must stand alone.
int run(const std::string& args, std::string* out = nullptr) {
    return verve::test_support::shell(verve::test_support::command(GL_ASSET_GEN_EXE, args) + " 2>/dev/null", out);
}

std::string write(const std::string& name, const nlohmann::json& j) {
    const fs::path p = dir() / name;
    std::ofstream(p) << j.dump();
    return "\"" + p.string() + "\"";
}

}  // namespace

TEST_CASE("validate cli: exit codes, --json, --ignore, --max-issues", "[cli][validate]") {
    const std::string good = write("good.gltf", verve::gl_asset_gen::test::quad_document());
    auto broken_doc = verve::gl_asset_gen::test::quad_document();
    broken_doc["nodes"][0]["mesh"] = 9;
    broken_doc["nodes"][0]["customProperty"] = true;
    const std::string bad = write("bad.gltf", broken_doc);

    std::string out;
    CHECK(run("validate " + good, &out) == 0);
    CHECK(out.find("0 errors") != std::string::npos);
    CHECK(run("validate --json " + bad, &out) == 1);
    const auto report = nlohmann::json::parse(out);
    CHECK(report["uri"] == "bad.gltf");
    CHECK(report["issues"]["numErrors"] == 1);
    CHECK(report["issues"]["numWarnings"] == 1);
    bool unresolved = false;
    for (const auto& m : report["issues"]["messages"]) {
        if (m["code"] != "UNRESOLVED_REFERENCE") continue;
        unresolved = true;
        CHECK(m["pointer"] == "/nodes/0/mesh");
        CHECK(m["severity"] == 0);
    }
    CHECK(unresolved);
    CHECK(report.contains("validatorVersion"));
    CHECK(report["info"]["drawCallCount"] == 1);
    CHECK(run("validate --ignore UNRESOLVED_REFERENCE " + bad) == 0);
    CHECK(run("validate --json --max-issues 1 " + bad, &out) == 1);
    CHECK(nlohmann::json::parse(out)["issues"]["truncated"] == true);
    CHECK(run("validate --max-issues 0 " + bad) == 2);
    CHECK(run("validate --no-such-option " + good) == 2);
    CHECK(run("validate \"" + (dir() / "missing.gltf").string() + "\"") == 3);
    // Compilation is unchanged beside the subcommand, and refuses what validate refuses.
    CHECK(run(good + " -o \"" + (dir() / "good.vmesh").string() + "\"") == 0);
    CHECK(run(bad + " -o \"" + (dir() / "bad.vmesh").string() + "\"") == 1);
    CHECK_FALSE(fs::exists(dir() / "bad.vmesh"));
}
