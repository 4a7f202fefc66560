// The catalogue of the project's own diagnostic codes is the "## Codes" table of
// docs/diagnostics.md; glTF-Validator's codes are kCatalogue in gl_asset_gen/src/validate/validate_issues.cpp.
// This test reads the sources of every tool, of common/ and of the web library, collects every code they can
// print, and checks that each is in one of the two catalogues, that the table names no code the
// sources no longer use, and that its rows are sorted and unique.
//
// What counts as a code used (string literals, comments skipped):
// - a literal that is a CamelCase word of two humps or more ("BadTexIndex"), wherever it stands:
//   codes are passed through helpers, ternaries and constants, so no call shape is assumed;
//   kNotCodes lists the few such literals that are not codes;
// - "error[X]" or "warning[X]" inside a literal (messages printed by hand);
// - any identifier-shaped literal starting upper-case (UPPER_SNAKE, one word) as the first argument of a
// reporting
//   call (make_error, fail, error, warning, add, at_offset), or as either branch of a ternary there;
// - the `ErrorCode::X` enumerators of the format readers (printed by error_code_name), and the JS
//   `code: 'X'` properties.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = VERVE_SOURCE_DIR;

// CamelCase literals in the sources that name something else (GL usages, algorithms, formats).
const std::set<std::string> kNotCodes = {"FormatError", "IndexBuffer", "MikkTSpace", "NaN", "VertexBuffer", "WxH"};

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    REQUIRE(in.good());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Literal {
    std::string text;    // the literal's contents, escapes left as written
    std::string before;  // the code (comments and literals blanked) up to the literal, at most 120 chars
};

// Splits a C++ or JavaScript source into its string literals and its code with comments and
// literals blanked. Template literals (`...`) and raw strings count as literals too; that is
// enough for code names, which never hold quotes.
void split_source(const std::string& src, std::vector<Literal>& literals, std::string& code) {
    code.clear();
    for (std::size_t i = 0; i < src.size();) {
        const char c = src[i];
        if (c == '/' && i + 1 < src.size() && src[i + 1] == '/') {
            while (i < src.size() && src[i] != '\n') ++i;
        } else if (c == '/' && i + 1 < src.size() && src[i + 1] == '*') {
            const std::size_t end = src.find("*/", i + 2);
            i = end == std::string::npos ? src.size() : end + 2;
            code += ' ';
        } else if (c == '"' || c == '\'' || c == '`') {
            // A C++ char literal such as '"' or '\'' is one of these too; it is short and harmless.
            std::size_t k = i + 1;
            while (k < src.size() && src[k] != c && !(c != '`' && src[k] == '\n')) k += src[k] == '\\' ? 2 : 1;
            const std::size_t start = code.size() > 120 ? code.size() - 120 : 0;
            literals.push_back({src.substr(i + 1, std::min(k, src.size()) - i - 1), code.substr(start)});
            code += c == '`' ? "``" : "\"\"";
            i = k + 1;
        } else {
            code += c;
            ++i;
        }
    }
}

struct Uses {
    std::map<std::string, std::set<std::string>> where;  // code -> files using it
    void add(const std::string& code, const fs::path& file) {
        where[code].insert(fs::relative(file, kRoot).generic_string());
    }
};

void scan_file(const fs::path& file, Uses& uses) {
    static const std::regex camel(R"(^[A-Z][a-z0-9]+(?:[A-Z][A-Za-z0-9]*)+$)");
    static const std::regex word(R"(^[A-Z][A-Za-z0-9_]*$)");
    static const std::regex printed(R"((?:error|warning)\[([A-Za-z][A-Za-z0-9_]*)\])");
    // The code before a literal in a reporting call's first argument, possibly inside a ternary
    // whose other branch came first ("add(which == 0 ? " or "add(which == 0 ? "" : ").
    static const std::regex call(
        R"(\b(?:make_error|fail|error|warning|add|at_offset)\(\s*(?:[^();]*\?\s*(?:""\s*:\s*)?)?$)");
    static const std::regex js_code_property(R"(\bcode:\s*$)");
    static const std::regex enumerator(R"(\bErrorCode::([A-Z][A-Za-z0-9]*))");

    std::vector<Literal> literals;
    std::string code;
    split_source(read_text(file), literals, code);
    for (const Literal& l : literals) {
        if (std::regex_match(l.text, camel) && kNotCodes.count(l.text) == 0) uses.add(l.text, file);
        for (std::sregex_iterator m(l.text.begin(), l.text.end(), printed), end; m != end; ++m) uses.add((*m)[1], file);
        if (std::regex_match(l.text, word) &&
            (std::regex_search(l.before, call) || std::regex_search(l.before, js_code_property)))
            uses.add(l.text, file);
    }
    for (std::sregex_iterator m(code.begin(), code.end(), enumerator), end; m != end; ++m) uses.add((*m)[1], file);
}

Uses scan_sources() {
    Uses uses;
    const std::vector<std::pair<std::string, std::vector<std::string>>> parts = {
        {"common", {".cpp", ".h"}},       {"formats", {".cpp", ".h"}}, {"gl_asset_gen", {".cpp", ".h"}},
        {"gen_demo_hdr", {".cpp", ".h"}}, {"ltc_fit", {".cpp", ".h"}}, {"runtime", {".cpp", ".h"}},
        {"web/src", {".js", ".mjs"}},
    };
    for (const auto& [dir, extensions] : parts) {
        REQUIRE(fs::is_directory(kRoot / dir));
        std::vector<fs::path> files;
        for (const auto& e : fs::recursive_directory_iterator(kRoot / dir)) {
            const std::string ext = e.path().extension().string();
            if (e.is_regular_file() && std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
                files.push_back(e.path());
        }
        INFO(dir);
        CHECK(!files.empty());
        for (const auto& f : files) scan_file(f, uses);
    }
    return uses;
}

// The enumerators of fmt::ErrorCode (formats/include/verve/formats/error.h), in order.
std::vector<std::string> format_error_codes() {
    const std::string src = read_text(kRoot / "formats/include/verve/formats/error.h");
    const std::size_t begin = src.find("enum class ErrorCode");
    REQUIRE(begin != std::string::npos);
    const std::string body = src.substr(begin, src.find("};", begin) - begin);
    const std::regex enumerator(R"(\n\s+([A-Z][A-Za-z0-9]*),)");
    std::vector<std::string> out;
    for (std::sregex_iterator m(body.begin(), body.end(), enumerator), end; m != end; ++m) out.push_back((*m)[1]);
    return out;
}

// The codes of gl_asset_gen's glTF-Validator catalogue: its CodeInfo{"CODE", severity} rows.
std::set<std::string> validator_catalogue() {
    const std::string src = read_text(kRoot / "gl_asset_gen/src/validate/validate_issues.cpp");
    const std::regex row(R"rx(CodeInfo\{"([A-Z0-9_]+)")rx");
    std::set<std::string> out;
    for (std::sregex_iterator m(src.begin(), src.end(), row), end; m != end; ++m) out.insert((*m)[1]);
    return out;
}

// The rows "| `Code` | ..." of the "## Codes" section of docs/diagnostics.md, in order.
std::vector<std::string> own_catalogue() {
    std::istringstream doc(read_text(kRoot / "docs/diagnostics.md"));
    const std::regex row(R"(^\| `([A-Za-z][A-Za-z0-9_]*)` \|.*)");
    std::vector<std::string> out;
    bool in_section = false;
    for (std::string line; std::getline(doc, line);) {
        if (line.starts_with("## ")) in_section = line == "## Codes";
        std::smatch m;
        if (in_section && std::regex_match(line, m, row)) out.push_back(m[1]);
    }
    return out;
}

}  // namespace

TEST_CASE("diagnostic codes: every code used is catalogued, every catalogued code is used", "[diag][docs]") {
    // Catch runs the test case once per section: read the sources once.
    static const Uses uses = scan_sources();
    const std::set<std::string> validator = validator_catalogue();
    const std::vector<std::string> rows = own_catalogue();
    REQUIRE(validator.size() > 100);  // the parse of validate_issues.cpp found the table
    REQUIRE(rows.size() > 50);        // the parse of docs/diagnostics.md found the table
    const std::set<std::string> own(rows.begin(), rows.end());

    SECTION("sorted, unique, apart from glTF-Validator's") {
        CHECK(own.size() == rows.size());
        CHECK(std::is_sorted(rows.begin(), rows.end()));
        for (const auto& c : own) {
            INFO(c << " is a glTF-Validator code: it belongs in validate_issues.cpp, not in "
                      "docs/diagnostics.md");
            CHECK(validator.count(c) == 0);
        }
    }
    SECTION("each code a source uses is in a catalogue") {
        for (const auto& [c, files] : uses.where) {
            if (validator.count(c) || own.count(c)) continue;
            std::string list;
            for (const auto& f : files) list += " " + f;
            FAIL_CHECK(c << " (used in" << list
                         << ") is in no catalogue: add a row to docs/diagnostics.md, \"## Codes\"");
        }
    }
    SECTION("each row of the table is used by a source") {
        for (const auto& c : rows) {
            INFO(c << " is in docs/diagnostics.md but no source uses it: remove its row");
            CHECK(uses.where.count(c) == 1);
        }
    }
    SECTION("the format readers' codes are the same in C++, the JS library and container.md") {
        const std::string container = read_text(kRoot / "docs/formats/container.md");
        const auto codes = format_error_codes();
        REQUIRE(codes.size() >= 10);
        for (const auto& c : codes) {
            INFO(c);
            CHECK(own.count(c) == 1);
            CHECK(container.find("| `" + c + "` |") != std::string::npos);
            REQUIRE(uses.where.count(c) == 1);
            const auto& files = uses.where.at(c);
            CHECK(std::any_of(files.begin(), files.end(),
                              [](const std::string& f) { return f.starts_with("web/src/"); }));
        }
    }
    SECTION("the codes the docs show in printed diagnostics are catalogued") {
        // "file: error[Code]: ..." examples in docs/ and the README ("Code" itself is the placeholder).
        const std::regex printed(R"((?:error|warning|info|hint)\[([A-Za-z][A-Za-z0-9_]*)\])");
        std::vector<fs::path> docs = {kRoot / "README.md"};
        for (const auto& e : fs::recursive_directory_iterator(kRoot / "docs"))
            if (e.is_regular_file() && e.path().extension() == ".md") docs.push_back(e.path());
        for (const auto& d : docs) {
            const std::string text = read_text(d);
            for (std::sregex_iterator m(text.begin(), text.end(), printed), end; m != end; ++m) {
                const std::string c = (*m)[1];
                INFO(d.string() << " shows " << c);
                CHECK((c == "Code" || own.count(c) == 1 || validator.count(c) == 1));
            }
        }
    }
}
