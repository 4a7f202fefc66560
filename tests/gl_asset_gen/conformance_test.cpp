// Conformance over ../shared/corpus: every model compiles, or fails with the error its content
// calls for; every output passes the vmesh reader's full validation (what vinspect --verify runs)
// and, when the vinspect tool is built, vinspect --verify itself. The validator's unresolved_*
// fixtures give BadTexIndex with the right JSON pointer.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "corpus.h"
#include "process.h"
#include "scratch_dir.h"
#include "verve/formats/file_io.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace fs = std::filesystem;

namespace {

struct Expected {
    verve::diag::ExitCode exit;
    const char* code;  // the first error's code
};

// Models whose content calls for an error (relative to models/). Everything else must compile.
const std::map<std::string, Expected>& expected_failures() {
    static const std::map<std::string, Expected> m = {
        // The corpus copy lacks Textures/MetallicRoughness_Nodes.png, which the material samples.
        {"negative-scale/Node_NegativeScale_00.gltf", {verve::diag::ExitCode::Io, "IoError"}},
        {"negative-scale/Node_NegativeScale_01.gltf", {verve::diag::ExitCode::Io, "IoError"}},
        {"negative-scale/Node_NegativeScale_02.gltf", {verve::diag::ExitCode::Io, "IoError"}},
    };
    return m;
}

fs::path out_dir() {
    return verve::test_support::scratch_dir("gl_asset_gen_conformance");
}

std::string first_error(const verve::diag::Reporter& r) {
    for (const auto& d : r.diagnostics()) {
        if (d.severity == verve::diag::Severity::Error) return d.code;
    }
    return "";
}

}  // namespace

TEST_CASE("conformance: every corpus model compiles or fails as its content calls for", "[conformance]") {
    VERVE_REQUIRE_CORPUS("models");
    std::vector<fs::path> models;
    for (const auto& e : fs::recursive_directory_iterator(test::corpus() / "models")) {
        const auto ext = e.path().extension();
        if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) models.push_back(e.path());
    }
    std::sort(models.begin(), models.end());
    REQUIRE(models.size() >= 20);
    std::size_t compiled = 0, failed_as_expected = 0;
    for (const auto& path : models) {
        const std::string rel = fs::relative(path, test::corpus() / "models").generic_string();
        INFO(rel);
        const fs::path out = out_dir() / (path.stem().string() + ".vmesh");
        fs::remove(out);
        verve::diag::Reporter r;
        const auto result = run(path, out, Options{}, std::nullopt, r);
        const auto it = expected_failures().find(rel);
        if (it == expected_failures().end()) {
            if (result.exit != verve::diag::ExitCode::Ok) {
                std::ostringstream s;
                r.print(s);
                FAIL_CHECK(rel << " did not compile:\n" << s.str());
                continue;
            }
            const auto bytes = verve::fmt::read_file(out);
            REQUIRE(bytes);
            const auto mesh = verve::vmesh::read(*bytes);
            CHECK(mesh.ok());
#ifdef VINSPECT_EXE
            const std::string verify =
                verve::test_support::command(VINSPECT_EXE, "--verify " + verve::test_support::quote(out.string()));
            CHECK(verve::test_support::shell(verify) == 0);
#endif
            ++compiled;
        } else {
            CHECK(result.exit == it->second.exit);
            CHECK(first_error(r) == it->second.code);
            CHECK_FALSE(fs::exists(out));
            ++failed_as_expected;
        }
    }
    WARN(models.size() << " corpus models: " << compiled << " compiled and verified, " << failed_as_expected
                       << " failed with the expected error");
}

TEST_CASE("conformance: unresolved_* validator fixtures give BadTexIndex at the right pointer", "[conformance]") {
    VERVE_REQUIRE_CORPUS("validator/test/base/data/material");
    const fs::path base = test::corpus() / "validator/test/base/data";
    std::size_t checked = 0;
    for (const char* dir : {"material", "texture"}) {
        for (const auto& e : fs::directory_iterator(base / dir)) {
            const std::string name = e.path().filename().string();
            if (name.rfind("unresolved_", 0) != 0 || e.path().extension() != ".gltf") continue;
            INFO(name);
            // Upstream's expected report names the pointer of its UNRESOLVED_REFERENCE.
            std::ifstream rf(e.path().string() + ".report.json");
            const auto report = nlohmann::json::parse(rf);
            std::string pointer;
            for (const auto& m : report["issues"]["messages"]) {
                if (m["code"] == "UNRESOLVED_REFERENCE") pointer = m["pointer"];
            }
            REQUIRE_FALSE(pointer.empty());
            verve::diag::Reporter r;
            const auto result = run(e.path(), out_dir() / "unresolved.vmesh", Options{}, std::nullopt, r);
            CHECK(result.exit == verve::diag::ExitCode::InvalidInput);
            bool found = false;
            for (const auto& d : r.diagnostics()) {
                if (d.code == "BadTexIndex") {
                    CHECK(d.pointer == pointer);
                    found = true;
                }
            }
            CHECK(found);
            ++checked;
        }
    }
    CHECK(checked == 7);
}
