// The thin main: options, --help, exit codes (0 ok, 1 invalid input, 2 command line, 3 I/O).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "buildsys_support.h"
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
    for (const char* s :
         {"--output", "--report", "--max-texture-size", "--no-optimize", "--flatten-instances",
          "Exit codes: 0 ok, 1 invalid input, 2 command line, 3 I/O error, 4 internal error."}) {
        CHECK(out.find(s) != std::string::npos);
    }
}

TEST_CASE("cli: exit codes", "[cli]") {
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "gl_asset_gen_cli_tmp";
    fs::create_directories(dir);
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
    CHECK(run_cli("\"" + good.string() + "\"") == 2);  // no -o
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --max-texture-size 0") ==
          2);  // rejected, not clamped
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --max-texture-size 99999") == 2);
    CHECK(run_cli("\"" + good.string() + "\" " + out + " --bogus") == 2);
    CHECK(run_cli("\"" + good.string() + "\" -o \"" + (dir / "no/such/dir/out.vmesh").string() + "\"") == 3);
}
