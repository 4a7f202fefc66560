// The ltc_fit command: exit codes, the file it writes, the report, determinism across --jobs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "damaged_container.h"
#include "scratch_dir.h"
#include "verve/formats/file_io.h"
#include "verve/formats/ltc.h"
#include "verve/ltc_fit/tool.h"

using namespace verve;
namespace fs = std::filesystem;

namespace {

int run_tool(std::vector<std::string> args, std::string* out_text = nullptr, std::string* err_text = nullptr) {
    args.insert(args.begin(), "ltc_fit");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int rc = ltc_fit::main_with_args(static_cast<int>(argv.size()), argv.data(), out, err);
    if (out_text) *out_text = out.str();
    if (err_text) *err_text = err.str();
    return rc;
}

fs::path scratch_dir() {
    return verve::test_support::scratch_dir("tests/ltc_fit_scratch");
}

std::vector<std::uint8_t> slurp(const fs::path& p) {
    auto r = fmt::read_file(p);
    REQUIRE(r.ok());
    return *r;
}

}  // namespace

TEST_CASE("ltc_fit rejects bad command lines with exit code 2", "[ltc_fit][tool]") {
    const std::string out = (scratch_dir() / "never.bin").string();
    std::string err;
    CHECK(run_tool({}, nullptr, &err) == 2);  // -o is required
    CHECK(err.find("error[CommandLine]") != std::string::npos);
    CHECK(run_tool({"-o", out, "--size", "1"}) == 2);
    CHECK(run_tool({"-o", out, "--size", "5000"}) == 2);
    CHECK(run_tool({"-o", out, "--jobs", "0"}) == 2);
    CHECK(run_tool({"-o", out, "--size", "abc"}) == 2);
    CHECK(run_tool({"-o", out, "--no-such-flag"}) == 2);
    CHECK(!fs::exists(out));
    std::string help;
    CHECK(run_tool({"--help"}, &help) == 0);
    CHECK(help.find("Exit codes") != std::string::npos);
}

TEST_CASE("ltc_fit writes a valid ltc.bin, the same bytes whatever --jobs", "[ltc_fit][tool]") {
    const fs::path a = scratch_dir() / "a.bin", b = scratch_dir() / "b.bin";
    REQUIRE(run_tool({"-o", a.string(), "--size", "8", "--jobs", "1"}) == 0);
    REQUIRE(run_tool({"-o", b.string(), "--size", "8", "--jobs", "2"}) == 0);
    const auto bytes = slurp(a);
    CHECK(bytes == slurp(b));
    auto tables = ltc::read(bytes);
    REQUIRE(tables.ok());
    CHECK(tables->size == 8);
    CHECK(tables->encoding == ltc::Encoding::Float32);
    CHECK(tables->stats.empty());
    CHECK(tables->min_alpha == Approx(1e-4));
    CHECK(tables->max_theta_deg == Approx(89.5));
    CHECK(ltc::validate(*tables).ok());
    // Normal incidence, alpha = 1: isotropic, and the albedo 1 - ln 2 (ggx_test.cpp).
    CHECK(tables->ltc1[7][0] == 1.0f);
    CHECK(tables->ltc1[7][1] == 0.0f);
    CHECK(tables->ltc2[7][0] == Approx(1.0 - std::log(2.0)).epsilon(0.005));
}

TEST_CASE("ltc_fit stores float16 with --half and writes the report and per-cell statistics with --report",
          "[ltc_fit][tool]") {
    const fs::path bin = scratch_dir() / "half.bin", report = scratch_dir() / "half.json";
    REQUIRE(run_tool({"-o", bin.string(), "--size", "6", "--half", "--report", report.string(), "--report-samples",
                      "256"}) == 0);
    auto tables = ltc::read(slurp(bin));
    REQUIRE(tables.ok());
    CHECK(tables->encoding == ltc::Encoding::Float16);
    REQUIRE(tables->stats.size() == 36);
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    CHECK(j["format"] == "verve-ltc-fit-report");
    CHECK(j["settings"]["size"] == 6);
    CHECK(j["settings"]["encoding"] == "float16");
    CHECK(j["cells"].size() == 36);
    CHECK(j["summary"]["bands"].size() == 12);
    CHECK(j["summary"].contains("bands_float32"));
    for (const auto& c : j["cells"]) {
        CHECK(c["lobe_error_node"].get<double>() >= 0);
        CHECK(c["lobe_error_node"].get<double>() <= 2);
        CHECK(c.contains("fit_ms"));
    }
}

TEST_CASE("ltc_fit reports an unwritable output with exit code 3", "[ltc_fit][tool]") {
    std::string err;
    CHECK(run_tool({"-o", (scratch_dir() / "no" / "such" / "dir" / "x.bin").string(), "--size", "4"}, nullptr, &err) ==
          3);
    CHECK(err.find("error[") != std::string::npos);
}

namespace {

// Tables as --measure reads them: raw little-endian float32, table 1 then table 2.
std::vector<std::uint8_t> raw_tables(const ltc::Tables& t) {
    std::vector<std::uint8_t> out;
    auto put = [&](float f) {
        std::uint32_t u;
        std::memcpy(&u, &f, sizeof u);
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(u >> (8 * k)));
    };
    for (const auto& v : t.ltc1)
        for (float f : v) put(f);
    for (const auto& v : t.ltc2)
        for (float f : v) put(f);
    return out;
}

}  // namespace

TEST_CASE("ltc_fit --measure reports another program's tables like its own fit", "[ltc_fit][tool]") {
    const fs::path dir = scratch_dir();
    const fs::path bin = dir / "m_fit.bin", rep = dir / "m_fit.json";
    REQUIRE(run_tool({"-o", bin.string(), "--size", "6", "--report", rep.string(), "--report-samples", "256"}) == 0);
    auto fitted = ltc::read(slurp(bin));
    REQUIRE(fitted.ok());
    const fs::path raw = dir / "m.f32";
    REQUIRE(fmt::write_file_atomic(raw, raw_tables(*fitted)).ok());
    const fs::path bin2 = dir / "m_measured.bin", rep2 = dir / "m_measured.json";
    REQUIRE(run_tool({"--measure", raw.string(), "-o", bin2.string(), "--size", "6", "--report", rep2.string(),
                      "--report-samples", "256"}) == 0);
    std::ifstream in1(rep), in2(rep2);
    const auto j1 = nlohmann::json::parse(in1), j2 = nlohmann::json::parse(in2);
    REQUIRE(j2["cells"].size() == 36);
    for (std::size_t i = 0; i < 36; ++i) {
        CHECK(j2["cells"][i]["lobe_error_node"] == j1["cells"][i]["lobe_error_node"]);
        CHECK(j2["cells"][i]["lobe_error_mid"] == j1["cells"][i]["lobe_error_mid"]);
        CHECK(j2["cells"][i]["magnitude_error"] == j1["cells"][i]["magnitude_error"]);
    }
    // The fit's own ltc.bin, measured as it is, gives the same tables.
    const fs::path bin3 = dir / "m_measured_bin.bin";
    REQUIRE(run_tool({"--measure", bin.string(), "-o", bin3.string(), "--size", "6"}) == 0);
    for (const fs::path& file : {bin2, bin3}) {
        auto measured = ltc::read(slurp(file));
        REQUIRE(measured.ok());
        CHECK(measured->ltc1 == fitted->ltc1);
        CHECK(measured->ltc2 == fitted->ltc2);
    }

    // A file of the wrong size, a singular matrix, a missing file.
    std::string err;
    CHECK(run_tool({"--measure", raw.string(), "-o", (dir / "never.bin").string(), "--size", "7"}, nullptr, &err) == 1);
    CHECK(err.find("error[BadTableSize]") != std::string::npos);
    auto bytes = raw_tables(*fitted);
    std::fill(bytes.begin() + 16 * 9, bytes.begin() + 16 * 10, std::uint8_t{0});  // texel 9: all zero
    const fs::path bad = dir / "m_bad.f32";
    REQUIRE(fmt::write_file_atomic(bad, bytes).ok());
    CHECK(run_tool({"--measure", bad.string(), "-o", (dir / "never.bin").string(), "--size", "6"}, nullptr, &err) == 1);
    CHECK(err.find("error[BadDeterminant]: byte 144") != std::string::npos);
    CHECK(run_tool({"--measure", (dir / "no_such.f32").string(), "-o", (dir / "never.bin").string(), "--size", "6"}) ==
          3);
    CHECK(!fs::exists(dir / "never.bin"));
}

TEST_CASE("ltc_fit --measure reports a damaged ltc.bin with the format's code and byte offset", "[ltc_fit][tool]") {
    const fs::path dir = scratch_dir();
    const fs::path bin = dir / "mb_fit.bin";
    REQUIRE(run_tool({"-o", bin.string(), "--size", "4"}) == 0);
    std::string err;
    CHECK(run_tool({"--measure", bin.string(), "-o", (dir / "never.bin").string(), "--size", "5"}, nullptr, &err) == 1);
    CHECK(err.find("error[BadTableSize]") != std::string::npos);
    for (const auto& damaged : test_support::damaged_copies(slurp(bin), "mb")) {
        // The reader's own error, printed as vinspect prints it, is the reference.
        const auto expected = ltc::read(damaged.bytes);
        REQUIRE_FALSE(expected.ok());
        CHECK(expected.error().code == damaged.code);
        const fs::path file = dir / damaged.name;
        REQUIRE(fmt::write_file_atomic(file, damaged.bytes).ok());
        CHECK(run_tool({"--measure", file.string(), "-o", (dir / "never.bin").string(), "--size", "4"}, nullptr,
                       &err) == 1);
        CHECK(err == diag::format(diag::from_format_error(expected.error(), file.string())) + "\n");
    }
    CHECK(!fs::exists(dir / "never.bin"));
}
