// The thin main: options, --help, exit codes (0 ok, 1 invalid input, 2 command line, 3 I/O).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "buildsys_support.h"
#include "scratch_dir.h"
#include "test_gltf.h"

namespace fs = std::filesystem;

namespace {

// gl_asset_gen with `args` (shell words), stdout and stderr together in `output`.
int run_cli(const std::string& args, std::string* output = nullptr) {
    return verve::gl_asset_gen::test::shell(verve::gl_asset_gen::test::quote(GL_ASSET_GEN_EXE) + " " + args, output);
}

}  // namespace

TEST_CASE("cli: --help documents the options and the exit codes", "[cli]") {
    std::string out;
    CHECK(run_cli("--help", &out) == 0);
    for (const char* s : {"--output", "--report", "--max-texture-size", "--no-optimize", "--flatten-instances",
                          "Exit codes: 0 ok, 1 invalid input, 2 command line, 3 I/O error, 4 internal error."}) {
        CHECK(out.find(s) != std::string::npos);
    }
}

TEST_CASE("cli: exit codes", "[cli]") {
    const fs::path dir = verve::test_support::scratch_dir("gl_asset_gen_cli_tmp");
    const fs::path good = dir / "quad.gltf";
    std::ofstream(good) << verve::gl_asset_gen::test::quad_document().dump();
    auto bad_json = verve::gl_asset_gen::test::quad_document({}, 0);
    bad_json["materials"] = {{{"normalTexture", {{"index", 2}}}}};
    const fs::path bad = dir / "bad.gltf";
    std::ofstream(bad) << bad_json.dump();
    const std::string out = "-o \"" + (dir / "out.vmesh").string() + "\"";

    CHECK(run_cli("\"" + good.string() + "\" " + out) == 0);
    std::string text;
    CHECK(run_cli("\"" + bad.string() + "\" " + out, &text) == 1);
    CHECK(text.find("bad.gltf: error[BadTexIndex]: /materials/0/normalTexture/index is 2, but the asset has "
                    "0 textures") != std::string::npos);
    CHECK(run_cli("\"" + (dir / "missing.gltf").string() + "\" " + out) == 3);
    CHECK(run_cli("\"" + good.string() + "\"") == 2);                                   // no -o
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --max-texture-size 0") == 2);  // rejected, not clamped
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --max-texture-size 99999") == 2);
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --bogus") == 2);
    CHECK(run_cli("\"" + good.string() + "\" -o \"" + (dir / "no/such/dir/out.vmesh").string() + "\"") == 3);
}

TEST_CASE("cli: a tolerated validator Error compiles with a warning, --strict refuses it", "[cli]") {
    const fs::path dir = verve::test_support::scratch_dir("gl_asset_gen_cli_tmp");
    // The only flaw: an empty children array (glTF-Validator's EMPTY_ENTITY, an Error).
    const fs::path input = dir / "empty_children.gltf";
    std::ofstream(input) << verve::gl_asset_gen::test::quad_document({{"children", nlohmann::json::array()}}).dump();
    const fs::path output = dir / "empty_children.vmesh", report = dir / "empty_children.json";
    fs::remove(output);
    const std::string args =
        "\"" + input.string() + "\" -o \"" + output.string() + "\" --report \"" + report.string() + "\"";
    std::string text;
    CHECK(run_cli(args, &text) == 0);
    CHECK(text.find("empty_children.gltf: warning[EMPTY_ENTITY]: /nodes/0/children") != std::string::npos);
    CHECK(fs::exists(output));
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    CHECK(j["tolerated_errors"] == 1);
    bool listed = false;
    for (const auto& d : j["diagnostics"]) {
        listed = listed || (d["code"] == "EMPTY_ENTITY" && d["severity"] == "warning" && d["tolerated_error"] == true);
    }
    CHECK(listed);

    fs::remove(output);
    CHECK(run_cli(args + " --strict", &text) == 1);
    CHECK(text.find("empty_children.gltf: error[EMPTY_ENTITY]: /nodes/0/children") != std::string::npos);
    CHECK_FALSE(fs::exists(output));
    std::ifstream strict_in(report);
    const auto strict_report = nlohmann::json::parse(strict_in);
    CHECK(strict_report["exit_code"] == 1);
}
