// Data-driven golden tests of the command lines (after KTX-Software's tests/cli): each
// tests/cli/cases/NAME.json is one Catch2 test case "cli: NAME", and so one ctest test. A case runs
// one command of a tool in a fresh scratch directory and compares its exit code, standard output and
// standard error with the case's expected ones, line by line, after normalisation (cli_case.h), and
// the files the scratch directory holds afterwards (no partial output after a failure).
//
// VERVE_REGENERATE_GOLDENS=1 writes what the commands print now into the case files instead of
// comparing (review the diff, then commit it). Cases are registered when the executable starts, one
// per file, only for the tools this build has (a VERVE_TOOLS subset builds no vpreview, say); a case
// whose tool is built but fails to run fails.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_case.h"
#include "regenerate_goldens.h"

namespace fs = std::filesystem;
using verve::cli_test::Case;

namespace {

const fs::path kCases = fs::path(VERVE_SOURCE_DIR) / "tests/cli/cases";

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

void check_lines(const char* stream, const std::vector<std::string>& expected,
                 const std::vector<std::string>& got) {
    INFO(stream << " expected:\n" << joined(expected) << stream << " got:\n" << joined(got));
    CHECK(expected.size() == got.size());
    for (std::size_t i = 0; i < std::min(expected.size(), got.size()); ++i) {
        INFO(stream << " line " << i + 1);
        CHECK(expected[i] == got[i]);
    }
}

void run_case(const fs::path& file) {
    Case c = verve::cli_test::load_case(file);
    const auto result = verve::cli_test::run_case(c, file.stem().string());
    if (verve::test_support::regenerate_goldens()) {
        c.write_expected(file, result);
        WARN("regenerated " << file.string());
        return;
    }
    INFO("case " << file.string() << "\ncommand: " << result.command
                 << "\n(VERVE_REGENERATE_GOLDENS=1 rewrites the case with what the tool prints now)");
    CHECK(result.exit == c.exit);
    check_lines("stdout", c.stdout_lines, result.stdout_lines);
    check_lines("stderr", c.stderr_lines, result.stderr_lines);
    check_lines("files_after", c.files_after, result.files_after);
}

struct CaseInvoker : Catch::ITestInvoker {
    explicit CaseInvoker(fs::path f) : file(std::move(f)) {}
    void invoke() const override { run_case(file); }
    fs::path file;
};

// One test case per case file whose tools are in this build.
const bool kRegistered = [] {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(kCases))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        if (!verve::cli_test::tools_built(f)) continue;
        const std::string name = "cli: " + f.stem().string();
        Catch::getMutableRegistryHub().registerTest(
            Catch::makeTestCase(new CaseInvoker(f), "", Catch::NameAndTags(name.c_str(), "[cli]"),
                                Catch::SourceLineInfo(__FILE__, __LINE__)));
    }
    return true;
}();

}  // namespace

TEST_CASE("cli: every case file parses and names a known tool", "[cli]") {
    std::size_t count = 0;
    for (const auto& e : fs::directory_iterator(kCases)) {
        if (e.path().extension() != ".json") continue;
        INFO(e.path().string());
        CHECK_NOTHROW(verve::cli_test::load_case(e.path()));
        // The stem names the ctest test: plain characters only (ctest splits names at ';').
        CHECK(std::regex_match(e.path().stem().string(), std::regex("[a-z0-9_]+")));
        ++count;
    }
    CHECK(count > 0);
    CHECK(kRegistered);
}
