// Loading, running, normalising and regenerating CLI golden cases (see cli_case.h).
#include "cli_case.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "../gl_asset_gen/buildsys_support.h"  // shell(), quote(), read_text(): the tests' one process runner

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace verve::cli_test {
namespace {

struct Tool {
    std::string placeholder;
    std::string path;  // empty: not built in this tree
};

// The tools, as CMake's target paths (tests/cli/CMakeLists.txt defines the ones this tree builds).
const std::vector<Tool>& tools() {
    static const std::vector<Tool> kTools = {
#ifdef GL_ASSET_GEN_EXE
        {"{gl_asset_gen}", GL_ASSET_GEN_EXE},
#else
        {"{gl_asset_gen}", ""},
#endif
#ifdef GEN_DEMO_HDR_EXE
        {"{gen_demo_hdr}", GEN_DEMO_HDR_EXE},
#else
        {"{gen_demo_hdr}", ""},
#endif
#ifdef LTC_FIT_EXE
        {"{ltc_fit}", LTC_FIT_EXE},
#else
        {"{ltc_fit}", ""},
#endif
#ifdef VINSPECT_EXE
        {"{vinspect}", VINSPECT_EXE},
#else
        {"{vinspect}", ""},
#endif
#ifdef VPREVIEW_EXE
        {"{vpreview}", VPREVIEW_EXE},
#else
        {"{vpreview}", ""},
#endif
    };
    return kTools;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    if (from.empty()) return;
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

std::string substitute(std::string command) {
    for (const Tool& t : tools()) {
        if (command.find(t.placeholder) == std::string::npos) continue;
        REQUIRE(!t.path.empty());
        replace_all(command, t.placeholder, gl_asset_gen::test::quote(t.path));
    }
    replace_all(command, "{source}", gl_asset_gen::test::quote(VERVE_SOURCE_DIR));
    return command;
}

std::vector<std::string> lines_of(const json& j, const char* key) {
    std::vector<std::string> out;
    if (!j.contains(key)) return out;
    for (const auto& l : j.at(key)) out.push_back(l.get<std::string>());
    return out;
}

}  // namespace

Case load_case(const fs::path& file) {
    try {
        const json j = json::parse(gl_asset_gen::test::read_text(file));
        Case c;
        c.command = j.at("command").get<std::string>();
        if (j.contains("files"))
            for (const auto& [name, content] : j.at("files").items())
                c.files.emplace_back(name, content.is_string() ? content.get<std::string>() : content.dump());
        for (const auto& b : lines_of(j, "before")) c.before.push_back(b);
        if (j.contains("damage")) {
            for (const auto& d : j.at("damage")) {
                Case::Damage dm;
                dm.file = d.at("file").get<std::string>();
                dm.offset = d.value("offset", std::int64_t{-1});
                dm.size = d.value("size", std::int64_t{-1});
                dm.xor_mask = d.value("xor", 0);
                if ((dm.offset < 0) == (dm.size < 0)) throw std::runtime_error("a damage names an offset or a size");
                c.damage.push_back(dm);
            }
        }
        c.exit = j.at("exit").get<int>();
        c.stdout_lines = lines_of(j, "stdout");
        c.stderr_lines = lines_of(j, "stderr");
        c.files_after = lines_of(j, "files_after");
        c.tolerance = j.value("tolerance", 0.0);
        return c;
    } catch (const std::exception& e) {
        throw std::runtime_error(file.string() + ": " + e.what());
    }
}

void Case::write_expected(const fs::path& file, const Result& result) const {
    json j = json::parse(gl_asset_gen::test::read_text(file));
    j["exit"] = result.exit;
    j["stdout"] = result.stdout_lines;
    j["stderr"] = result.stderr_lines;
    j["files_after"] = result.files_after;
    std::ofstream(file, std::ios::binary) << j.dump(2) << "\n";
}

bool tools_built(const fs::path& file) {
    const std::string text = gl_asset_gen::test::read_text(file);
    for (const Tool& t : tools())
        if (t.path.empty() && text.find(t.placeholder) != std::string::npos) return false;
    return true;
}

std::vector<std::string> normalise(const std::string& text, const fs::path& scratch) {
    std::string s = text;
    // Longest first: the tools live in the build tree, the scratch directory too.
    for (const Tool& t : tools()) replace_all(s, t.path, t.placeholder);
    replace_all(s, scratch.string(), "{tmp}");
    replace_all(s, VERVE_BINARY_DIR, "{build}");
    replace_all(s, VERVE_SOURCE_DIR, "{source}");
    static const std::regex duration(R"(\b\d+(\.\d+)?(e-?\d+)? ?(ms|s)\b)");
    s = std::regex_replace(s, duration, "<time>");
    // The temporary file of an atomic write is named after the process and a random number.
    static const std::regex temporary(R"(\.tmp\.\d+\.\d+)");
    s = std::regex_replace(s, temporary, ".tmp.<id>");
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) {
        while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
        out.push_back(line);
    }
    return out;
}

Result run_case(const Case& c, const std::string& name) {
    const fs::path root = fs::path(VERVE_BINARY_DIR) / "cli_tests";
    const fs::path scratch = root / name;
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    for (const auto& [file, text] : c.files) gl_asset_gen::test::write_text(scratch / file, text);
    for (const auto& b : c.before) {
        std::string output;
        const std::string command = substitute(b);
        INFO("before: " << command);
        const int rc = gl_asset_gen::test::shell(command, &output, scratch);
        INFO(output);
        REQUIRE(rc == 0);
    }
    for (const auto& d : c.damage) {
        const fs::path p = scratch / d.file;
        INFO("damage of " << p.string());
        REQUIRE(fs::is_regular_file(p));
        if (d.size >= 0) {
            REQUIRE(static_cast<std::uintmax_t>(d.size) <= fs::file_size(p));
            fs::resize_file(p, static_cast<std::uintmax_t>(d.size));
            continue;
        }
        auto bytes = gl_asset_gen::test::read_bytes(p);
        REQUIRE(static_cast<std::size_t>(d.offset) < bytes.size());
        bytes[static_cast<std::size_t>(d.offset)] ^= static_cast<std::uint8_t>(d.xor_mask);
        gl_asset_gen::test::write_bytes(p, bytes);
    }
    Result r;
    r.command = substitute(c.command);
    const fs::path err = root / (name + ".stderr");
    std::string out;
    r.exit =
        gl_asset_gen::test::shell("(" + r.command + ") 2> " + gl_asset_gen::test::quote(err.string()), &out, scratch);
    r.stdout_lines = normalise(out, scratch);
    r.stderr_lines = normalise(gl_asset_gen::test::read_text(err), scratch);
    fs::remove(err);
    // What the scratch directory holds now: the outputs of a success, and no partial or temporary
    // file after a failure.
    for (const auto& e : fs::recursive_directory_iterator(scratch))
        if (!e.is_directory()) r.files_after.push_back(fs::relative(e.path(), scratch).generic_string());
    std::sort(r.files_after.begin(), r.files_after.end());
    return r;
}

}  // namespace verve::cli_test
