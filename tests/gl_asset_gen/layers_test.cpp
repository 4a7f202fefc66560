// gl_asset_gen's stage folders stay layered: no #include runs from a stage to one listed after it
// in gl_asset_gen/layers.txt (the one statement of the order). Reads the source tree, builds nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "verve/formats/file_io.h"

namespace fs = std::filesystem;

namespace {

const fs::path kTool = fs::path(VERVE_SOURCE_DIR) / "gl_asset_gen";
constexpr const char* kRoot = "(root)";  // the shared types directly in src/ and include/verve/gl_asset_gen/

struct Source {
    std::string path;  // relative to gl_asset_gen/, '/'-separated
    std::string text;
};

std::string read_text(const fs::path& p) {
    const auto bytes = verve::fmt::read_file(p);
    INFO(p.string());
    REQUIRE(bytes);
    return std::string(bytes->begin(), bytes->end());
}

// The stage names of layers.txt, lowest first.
std::vector<std::string> read_order(const std::string& text) {
    std::vector<std::string> order;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::string stage;
        if (words >> stage) order.push_back(stage);
    }
    return order;
}

// The stage a file of gl_asset_gen/ belongs to, or "" when it is not one of the library's or
// the tool's sources (CMakeLists.txt and the like are not checked).
std::string stage_of(const std::string& path) {
    if (path == "main.cpp" || path.rfind("cli/", 0) == 0) return "cli";
    for (const std::string prefix : {"src/", "include/verve/gl_asset_gen/"}) {
        if (path.rfind(prefix, 0) != 0) continue;
        const std::string rest = path.substr(prefix.size());
        const auto slash = rest.find('/');
        return slash == std::string::npos ? kRoot : rest.substr(0, slash);
    }
    return "";
}

std::string normal(const fs::path& p) {
    return p.lexically_normal().generic_string();
}

// Every include of `sources` that runs to a later stage, and every file or include whose stage is
// not in `order`, one message each. Quoted includes resolve as the compiler would: beside the file,
// then on the library's paths (include/, and src/ for the private headers every stage shares).
std::vector<std::string> layer_violations(const std::vector<std::string>& order, const std::vector<Source>& sources) {
    std::map<std::string, std::size_t> level;
    for (std::size_t i = 0; i < order.size(); ++i) level[order[i]] = i;
    std::set<std::string> known;
    for (const auto& s : sources) known.insert(s.path);
    std::vector<std::string> out;
    const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
    for (const auto& s : sources) {
        const std::string from = stage_of(s.path);
        if (from.empty()) continue;
        if (!level.count(from)) {
            out.push_back(s.path + ": stage '" + from + "' is not in gl_asset_gen/layers.txt");
            continue;
        }
        std::istringstream lines(s.text);
        std::string line;
        while (std::getline(lines, line)) {
            std::smatch m;
            if (!std::regex_search(line, m, include)) continue;
            const std::string name = m[1];
            std::string target;  // the included file, relative to gl_asset_gen/
            if (name.rfind("verve/gl_asset_gen/", 0) == 0) {
                target = "include/" + name;
            } else {
                const std::string beside = normal(fs::path(s.path).parent_path() / name);
                if (known.count(beside))
                    target = beside;
                else if (known.count("src/" + name))
                    target = "src/" + name;
                else
                    continue;  // another library's header, or the system's
            }
            const std::string to = stage_of(target);
            if (!level.count(to)) {
                out.push_back(s.path + ": includes " + name + " of stage '" + to + "', not in gl_asset_gen/layers.txt");
            } else if (level[to] > level[from]) {
                out.push_back(s.path + " (" + from + ") includes " + name + " (" + to + "), a later stage");
            }
        }
    }
    return out;
}

std::vector<Source> tool_sources() {
    std::vector<Source> sources;
    for (const auto& e : fs::recursive_directory_iterator(kTool)) {
        const auto ext = e.path().extension();
        if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
        sources.push_back({fs::relative(e.path(), kTool).generic_string(), read_text(e.path())});
    }
    std::sort(sources.begin(), sources.end(), [](const Source& a, const Source& b) { return a.path < b.path; });
    return sources;
}

}  // namespace

TEST_CASE("layers: no include of gl_asset_gen runs to a later stage of layers.txt", "[layers]") {
    const auto order = read_order(read_text(kTool / "layers.txt"));
    REQUIRE(order.size() >= 3);
    CHECK(order.front() == kRoot);
    CHECK(order.back() == "cli");
    // Every stage named is a folder of the library (the list stays true when one is renamed).
    for (const auto& stage : order) {
        if (stage == kRoot || stage == "cli") continue;
        INFO(stage);
        CHECK(fs::is_directory(kTool / "src" / stage));
        CHECK(fs::is_directory(kTool / "include/verve/gl_asset_gen" / stage));
    }
    const auto sources = tool_sources();
    REQUIRE(sources.size() > 50);  // the whole tree was read
    const auto violations = layer_violations(order, sources);
    std::string all;
    for (const auto& v : violations) all += v + "\n";
    INFO(all);
    CHECK(violations.empty());
}

TEST_CASE("layers: a back edge, an unknown stage and a private header of a later stage are caught", "[layers]") {
    const std::vector<std::string> order = {kRoot, "load", "output", "cli"};
    const std::vector<Source> ok = {
        {"include/verve/gl_asset_gen/document.h", "#include <tiny_gltf.h>\n"},
        {"include/verve/gl_asset_gen/load/load.h", "#include \"verve/gl_asset_gen/document.h\"\n"},
        {"src/load/load.cpp",
         "#include \"verve/gl_asset_gen/load/load.h\"\n#include \"helper.h\"\n"
         "#include \"module_loader.h\"\n#include \"verve/formats/vmesh.h\"\n"},
        {"src/load/helper.h", "#pragma once\n"},
        {"src/module_loader.h", "#pragma once\n"},
        {"include/verve/gl_asset_gen/output/compile.h", "#include \"verve/gl_asset_gen/load/load.h\"\n"},
        {"main.cpp", "#include \"cli/commands.h\"\n#include \"verve/gl_asset_gen/output/compile.h\"\n"},
        {"cli/commands.h", "#pragma once\n"},
    };
    CHECK(layer_violations(order, ok).empty());

    auto bad = ok;
    bad.push_back({"src/load/decode.cpp", "  #  include \"verve/gl_asset_gen/output/compile.h\"\n"});
    bad.push_back({"src/output/private.h", "#pragma once\n"});
    bad.push_back({"src/load/peek.cpp", "#include \"../output/private.h\"\n"});
    bad.push_back({"src/cache/cache.cpp", "#include \"verve/gl_asset_gen/document.h\"\n"});
    bad.push_back({"src/load/cached.cpp", "#include \"verve/gl_asset_gen/cache/cache.h\"\n"});
    bad.push_back({"include/verve/gl_asset_gen/document2.h", "#include \"verve/gl_asset_gen/load/load.h\"\n"});
    const auto v = layer_violations(order, bad);
    REQUIRE(v.size() == 5);
    CHECK(v[0].find("src/load/decode.cpp (load) includes verve/gl_asset_gen/output/compile.h (output)") == 0);
    CHECK(v[1].find("src/load/peek.cpp (load) includes ../output/private.h (output)") == 0);
    CHECK(v[2].find("src/cache/cache.cpp: stage 'cache' is not in") == 0);
    CHECK(v[3].find("src/load/cached.cpp: includes verve/gl_asset_gen/cache/cache.h of stage 'cache'") == 0);
    CHECK(v[4].find("include/verve/gl_asset_gen/document2.h ((root)) includes") == 0);
}
