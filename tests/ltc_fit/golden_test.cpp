// A golden 8 x 8 table: the fit's output compared with a committed reference within tolerances,
// regenerated on purpose with VERVE_REGENERATE_GOLDENS=1 (then review the diff and commit it).
//
// Tolerances: the same build gives the same bits (the determinism test); another compiler or libm
// may move a Nelder-Mead path by rounding, and the fit then stops elsewhere within its tolerance.
// m20 is the least determined entry (docs/ltc.md) and gets a looser bound.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "regenerate_goldens.h"
#include "verve/ltc_fit/fit_table.h"

using namespace verve::ltc_fit;

TEST_CASE("the 8x8 table matches its golden reference", "[ltc_fit][golden]") {
    TableSettings s;
    s.size = 8;
    const TableFit fit = fit_table(s);
    nlohmann::json now = nlohmann::json::array();
    for (const CellFit& c : fit.cells)
        now.push_back({c.params.m00, c.params.m20, c.params.m02, c.params.m22, c.magnitude, c.fresnel, c.error});

    const std::filesystem::path path = std::filesystem::path(VERVE_SOURCE_DIR) / "tests/ltc_fit/golden/ltc_fit_8.json";
    if (verve::test_support::regenerate_goldens()) {
        std::ofstream(path) << now.dump(1) << "\n";
        WARN("regenerated " << path.string());
        return;
    }
    std::ifstream in(path);
    INFO("missing " << path.string() << ": run with VERVE_REGENERATE_GOLDENS=1");
    REQUIRE(in.good());
    const auto golden = nlohmann::json::parse(in);
    REQUIRE(golden.size() == now.size());
    // m00, m20, m02, m22, magnitude, fresnel, fit error
    const double tol[7] = {2e-3, 2e-2, 2e-3, 2e-3, 1e-5, 1e-5, 1e-3};
    for (std::size_t i = 0; i < now.size(); ++i) {
        for (std::size_t k = 0; k < 7; ++k) {
            const double g = golden[i][k].get<double>(), v = now[i][k].get<double>();
            INFO("cell " << i << " value " << k << ": golden " << g << ", now " << v);
            CHECK(std::fabs(v - g) <= tol[k] * std::max(1.0, std::fabs(g)));
        }
    }
}
