// docs/formats/*.md are the specs a WebGL2 runtime is written from: check that they agree with
// the code. Each record table must tile exactly the record size the code uses, and each format's
// chunk table must list the code's chunks, in order, with the same presence.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "../../formats/src/ltc_layout.h"
#include "../../formats/src/venv_layout.h"
#include "../../formats/src/vmesh_layout.h"

using namespace verve;

namespace {

std::string read_doc(const std::string& name) {
    std::ifstream in(std::string(VERVE_SOURCE_DIR) + "/docs/formats/" + name);
    REQUIRE(in.good());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// Size in bytes of a field type as the docs write it: u8, u16, u32, i32, u64, f32, optionally [n].
std::size_t type_size(const std::string& type) {
    static const std::map<std::string, std::size_t> kBase{{"u8", 1},  {"u16", 2}, {"u32", 4},  {"i32", 4},
                                                          {"u64", 8}, {"f32", 4}, {"slot", 32}};
    const std::smatch m = [&] {
        std::smatch r;
        std::regex_match(type, r, std::regex(R"((\w+)(?:\[(\d+)\])?)"));
        return r;
    }();
    REQUIRE(!m.empty());
    REQUIRE(kBase.count(m[1]) == 1);
    return kBase.at(m[1]) * (m[2].matched ? std::stoul(m[2]) : 1);
}

// Every "#### <name> record: N bytes" heading with its table of "| offset | type | field | ... |".
std::map<std::string, std::size_t> record_sizes(const std::string& doc) {
    std::map<std::string, std::size_t> out;
    const auto lines = lines_of(doc);
    const std::regex heading(R"(^#### (.+) record: (\d+) bytes$)");
    const std::regex row(R"(^\| (\d+) \| ([a-z0-9\[\]]+) \| .*)");
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::smatch h;
        if (!std::regex_match(lines[i], h, heading)) continue;
        const std::string name = h[1];
        const std::size_t declared = std::stoul(h[2]);
        std::size_t expected_offset = 0;
        for (std::size_t k = i + 1; k < lines.size() && !lines[k].starts_with("#"); ++k) {
            std::smatch r;
            if (!std::regex_match(lines[k], r, row)) continue;
            INFO(name << ": " << lines[k]);
            CHECK(std::stoul(r[1]) == expected_offset);
            expected_offset = std::stoul(r[1]) + type_size(r[2]);
        }
        INFO(name);
        CHECK(expected_offset == declared);
        out[name] = declared;
    }
    return out;
}

// The "| `TAG` | presence | ... |" rows of the "## Chunks" table, in order.
std::vector<std::pair<std::string, bool>> chunk_table(const std::string& doc) {
    std::vector<std::pair<std::string, bool>> out;
    const std::regex row(R"(^\| `([A-Z0-9]{4})` \| ([^|]+) \|.*)");
    bool in_section = false;
    for (const std::string& line : lines_of(doc)) {
        if (line.starts_with("## ")) in_section = line == "## Chunks";
        std::smatch m;
        if (in_section && std::regex_match(line, m, row)) out.emplace_back(m[1], m[2] == "required");
    }
    return out;
}

template <std::size_t N>
void check_chunks(const std::string& doc, const std::array<fmt::ChunkRule, N>& rules) {
    const auto table = chunk_table(doc);
    REQUIRE(table.size() == N);
    for (std::size_t i = 0; i < N; ++i) {
        CHECK(table[i].first == fmt::fourcc_string(rules[i].type));
        CHECK(table[i].second == rules[i].required);
    }
}

}  // namespace

TEST_CASE("docs: container.md matches the container code", "[docs]") {
    const auto sizes = record_sizes(read_doc("container.md"));
    CHECK(sizes.at("Header") == fmt::kHeaderSize);
    CHECK(sizes.at("Directory entry") == fmt::kDirectoryEntrySize);
}

TEST_CASE("docs: vmesh.md matches the vmesh code", "[docs]") {
    const std::string doc = read_doc("vmesh.md");
    const auto sizes = record_sizes(doc);
    CHECK(sizes.at("`PROV`") == vmesh::kProvenanceRecordSize);
    CHECK(sizes.at("`NODE`") == vmesh::kNodeRecordSize);
    CHECK(sizes.at("`SUBM`") == vmesh::kSubmeshRecordSize);
    CHECK(sizes.at("`MATL`") == vmesh::kMaterialRecordSize);
    CHECK(sizes.at("Texture slot") == 32);  // the "slot" type of the MATL table
    CHECK(sizes.at("`TEXR`") == vmesh::kTextureRecordSize);
    CHECK(sizes.at("`MRPH` header") == vmesh::kMorphHeaderSize);
    CHECK(sizes.at("`MRPH` target") == vmesh::kMorphTargetRecordSize);
    CHECK(sizes.at("`INST`") == vmesh::kInstanceStride);
    CHECK(sizes.at("`VENC`") == vmesh::kGeometryRecordSize);
    check_chunks(doc, vmesh::kRules);
    // The variant bit table names the bits the code derives.
    for (std::uint32_t bit = 1; bit <= vmesh::kKnownVariantBits; bit <<= 1)
        CHECK(doc.find("| " + std::to_string(bit) + " | `" + vmesh::variant_names(bit)[0] + "` |") !=
              std::string::npos);
}

TEST_CASE("docs: venv.md matches the venv code", "[docs]") {
    const std::string doc = read_doc("venv.md");
    const auto sizes = record_sizes(doc);
    CHECK(sizes.at("`ENVH`") == venv::kHeaderRecordSize);
    CHECK(sizes.at("`ENVX`") == venv::kExtensionRecordSize);
    CHECK(sizes.at("`LVLS`") == venv::kLevelRecordSize);
    CHECK(sizes.at("`SHIR`") == venv::kShRecordSize);
    check_chunks(doc, venv::kRules);
    // The title names the version the writer writes, and the 1.1 header field is documented.
    const std::string version = std::to_string(venv::kVersion.major) + "." + std::to_string(venv::kVersion.minor);
    CHECK(doc.find("(version " + version + ")") != std::string::npos);
    CHECK(doc.find("| 60 | f32 | radiance_scale |") != std::string::npos);
}

TEST_CASE("docs: ltc.md matches the ltc code", "[docs]") {
    const std::string doc = read_doc("ltc.md");
    const auto sizes = record_sizes(doc);
    CHECK(sizes.at("`LTCH`") == ltc::kHeaderRecordSize);
    CHECK(sizes.at("`LTCS`") == ltc::kCellStatsRecordSize);
    check_chunks(doc, ltc::kRules);
}
