// The test suite's own hygiene: every TEST_CASE name must survive catch_discover_tests. CTest
// splits a discovered name at ';' and Catch reads a name starting with "--" as an option, so such
// a test is silently never run (five were, until this check).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

TEST_CASE("every test name can be run by ctest", "[hygiene]") {
    const std::filesystem::path tests = std::filesystem::path(VERVE_SOURCE_DIR) / "tests";
    const std::regex test_case(R"re(TEST_CASE\(\s*"((?:[^"\\]|\\.)*)")re");
    std::vector<std::string> bad;
    std::size_t seen = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(tests)) {
        if (!entry.is_regular_file() || entry.path().extension() != ".cpp") continue;
        std::ifstream in(entry.path());
        std::stringstream text;
        text << in.rdbuf();
        const std::string s = text.str();
        for (std::sregex_iterator it(s.begin(), s.end(), test_case), end; it != end; ++it) {
            const std::string name = (*it)[1];
            ++seen;
            if (name.find(';') != std::string::npos || name.rfind("--", 0) == 0 || name.empty())
                bad.push_back(entry.path().filename().string() + ": \"" + name + "\"");
        }
    }
    for (const auto& b : bad) UNSCOPED_INFO(b);
    CHECK(seen > 100);
    CHECK(bad.empty());
}
