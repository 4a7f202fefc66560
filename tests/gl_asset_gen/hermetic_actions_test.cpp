// Every action of an emitted Ninja graph run in a bubblewrap sandbox holding only its declared
// inputs (scripts/scale/hermetic-actions): the property remote execution depends on.
#include <catch2/catch.hpp>

#include "buildsys_support.h"
#include "scale_library.h"

namespace fs = std::filesystem;
using namespace verve::gl_asset_gen;

namespace {

std::string emit_ninja(const std::string& inputs = "lib") {
    return test::quote(GL_ASSET_GEN_EXE) + " batch " + inputs +
           " --out-dir out --emit-ninja assets.ninja --max-texture-size 256 --keep-extension";
}

std::string hermetic_actions(const fs::path& ninja_file) {
    return test::quote((fs::path(VERVE_SOURCE_DIR) / "scripts/scale/hermetic-actions").string()) + " " +
           test::quote(ninja_file.string());
}

}  // namespace

TEST_CASE("hermetic: every emitted action gives the same bytes in a sandbox of its declared inputs",
          "[scale][hermetic]") {
    const fs::path dir = test::fresh_dir("hermetic_actions");
    const std::size_t assets = test::write_scale_library(dir / "lib", false);
    REQUIRE(test::shell(emit_ninja(), nullptr, dir) == 0);
    std::string log;
    const int status = test::shell(hermetic_actions(dir / "assets.ninja"), &log, dir);
    INFO(log);
    CHECK(status == 0);
    CHECK(log.find("hermetic-actions: " + std::to_string(assets) + " actions: " + std::to_string(assets - 1) +
                   " built byte-identical in the sandbox, 1 failed alike, 0 mismatched") != std::string::npos);
    // The asset whose URI names a file outside its directory (and so outside its declared inputs)
    // fails in the sandbox exactly as it does unsandboxed.
    CHECK(log.find("failed alike out/refused/escape.gltf.vmesh: exit 1, error[UriEscapesRoot]") != std::string::npos);
    CHECK(fs::exists(dir / "out/samples/mixed_materials.gltf.vmesh"));  // the unsandboxed outputs stay, as ninja's
}

TEST_CASE("hermetic: the sandbox catches an input the graph does not declare", "[scale][hermetic]") {
    const fs::path dir = test::fresh_dir("hermetic_undeclared");
    fs::create_directories(dir / "lib");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "lib", fs::copy_options::recursive);
    REQUIRE(test::shell(emit_ninja("lib/mixed_materials.gltf"), nullptr, dir) == 0);
    // Drop the .bin from one build line, as an emitter that missed a URI would.
    std::string ninja = test::read_text(dir / "assets.ninja");
    const std::string declared = " lib/mixed_materials.bin";
    const auto at = ninja.find(declared);
    REQUIRE(at != std::string::npos);
    ninja.erase(at, declared.size());
    test::write_text(dir / "assets.ninja", ninja);
    std::string log;
    CHECK(test::shell(hermetic_actions(dir / "assets.ninja"), &log, dir) == 1);
    INFO(log);
    CHECK(log.find("MISMATCH out/mixed_materials.gltf.vmesh: exit status 0 unsandboxed") != std::string::npos);
    CHECK(log.find(" 1 mismatched") != std::string::npos);
}
