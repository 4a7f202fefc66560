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
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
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

// Whether two lines are the same text with numbers equal within `tolerance` (relative, or absolute
// near zero): floats a tool computes may move in their last bits with another compiler or libm.
bool same_within(const std::string& expected, const std::string& got, double tolerance) {
    if (expected == got) return true;
    if (tolerance <= 0) return false;
    static const std::regex number(R"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)");
    auto split = [](const std::string& s, std::vector<std::string>& text, std::vector<double>& values) {
        std::size_t at = 0;
        for (std::sregex_iterator m(s.begin(), s.end(), number), end; m != end; ++m) {
            text.push_back(s.substr(at, static_cast<std::size_t>(m->position()) - at));
            values.push_back(std::stod(m->str()));
            at = static_cast<std::size_t>(m->position() + m->length());
        }
        text.push_back(s.substr(at));
    };
    std::vector<std::string> text_a, text_b;
    std::vector<double> a, b;
    split(expected, text_a, a);
    split(got, text_b, b);
    if (text_a != text_b || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::abs(a[i] - b[i]) > tolerance * std::max(1.0, std::max(std::abs(a[i]), std::abs(b[i])))) return false;
    return true;
}

void check_lines(const char* stream, const std::vector<std::string>& expected, const std::vector<std::string>& got,
                 double tolerance = 0) {
    INFO(stream << " expected:\n" << joined(expected) << stream << " got:\n" << joined(got));
    CHECK(expected.size() == got.size());
    for (std::size_t i = 0; i < std::min(expected.size(), got.size()); ++i) {
        INFO(stream << " line " << i + 1 << ": expected '" << expected[i] << "', got '" << got[i] << "'");
        CHECK(same_within(expected[i], got[i], tolerance));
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
    check_lines("stdout", c.stdout_lines, result.stdout_lines, c.tolerance);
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
        Catch::getMutableRegistryHub().registerTest(Catch::makeTestCase(new CaseInvoker(f), "",
                                                                        Catch::NameAndTags(name.c_str(), "[cli]"),
                                                                        Catch::SourceLineInfo(__FILE__, __LINE__)));
    }
    return true;
}();

}  // namespace

TEST_CASE("cli: every case file parses and names a known tool", "[cli]") {
    const std::set<std::string> known = {"{gl_asset_gen}", "{gen_demo_hdr}", "{ltc_fit}",
                                         "{vinspect}",     "{vpreview}",     "{source}"};
    const std::regex placeholder(R"(\{[a-z_]+\})");
    std::set<std::string> tools_used;
    std::size_t count = 0;
    for (const auto& e : fs::directory_iterator(kCases)) {
        if (e.path().extension() != ".json") continue;
        INFO(e.path().string());
        Case c;
        REQUIRE_NOTHROW(c = verve::cli_test::load_case(e.path()));
        std::vector<std::string> commands = c.before;
        commands.push_back(c.command);
        for (const auto& command : commands) {
            for (std::sregex_iterator m(command.begin(), command.end(), placeholder), end; m != end; ++m) {
                INFO(command);
                CHECK(known.count(m->str()) == 1);
                tools_used.insert(m->str());
            }
        }
        // The stem names the ctest test: plain characters only (ctest splits names at ';').
        CHECK(std::regex_match(e.path().stem().string(), std::regex("[a-z0-9_]+")));
        ++count;
    }
    CHECK(count > 0);
    CHECK(kRegistered);
    // Every tool has cases (its main uses and its errors).
    for (const char* tool : {"{gl_asset_gen}", "{gen_demo_hdr}", "{ltc_fit}", "{vinspect}", "{vpreview}"}) {
        INFO(tool);
        CHECK(tools_used.count(tool) == 1);
    }
}

TEST_CASE("cli: numbers on a line compare within the case's tolerance", "[cli]") {
    CHECK(same_within("sh [0.0209808, 8.1015625]", "sh [0.0209808, 8.1015625]", 0));
    CHECK_FALSE(same_within("sh [0.0209808]", "sh [0.0209809]", 0));
    CHECK(same_within("sh [0.0209808, 8.1015625]", "sh [0.02098081, 8.10156]", 1e-5));
    CHECK_FALSE(same_within("sh [0.0209808]", "sh [0.0219808]", 1e-5));
    CHECK_FALSE(same_within("face 8", "size 8", 1e-5));  // the text around the numbers must match
    CHECK_FALSE(same_within("1, 2", "1, 2, 3", 1e-5));   // and their count
}
