// The split-sum table against independent values.
#include <catch2/catch.hpp>

#include <cmath>

#include "verve/formats/dfg.h"
#include "verve/runtime/dfg.h"

using namespace verve::runtime;

TEST_CASE("DFG: a mirror reflects everything, GGX alpha 1 at normal incidence has the closed form", "[dfg]") {
    // Roughness 0: G = 1, the lobe is a delta: scale + bias = 1 and bias = Fc(1) = 0 at N.V = 1.
    const auto mirror = integrate_dfg(1.0f, 0.0f, 1024);
    CHECK(mirror[0] + mirror[1] == Approx(1.0).margin(2e-3));
    CHECK(mirror[1] == Approx(0.0).margin(1e-3));
    // alpha = 1 (roughness 1), N.V = 1, F = 1: the directional albedo of the height-correlated
    // Smith GGX lobe is 1 - ln 2 (docs/ltc.md, tested in ltc_fit by the same closed form).
    const auto rough = integrate_dfg(1.0f, 1.0f, 1 << 16);
    CHECK(rough[0] + rough[1] == Approx(1.0 - std::log(2.0)).epsilon(0.01));
}

TEST_CASE("DFG: the albedo stays in [0, 1] and falls with roughness away from grazing", "[dfg]") {
    const auto table = make_dfg_table(16, 256);
    REQUIRE(table.size() == 256);
    for (std::uint32_t y = 0; y < 16; ++y)
        for (std::uint32_t x = 0; x < 16; ++x) {
            const auto e = table[x + 16 * y];
            CHECK(e[0] >= 0);
            CHECK(e[1] >= 0);
            CHECK(e[0] + e[1] <= 1.001f);
            if (y > 0 && x >= 4) CHECK(e[0] + e[1] <= table[x + 16 * (y - 1)][0] + table[x + 16 * (y - 1)][1] + 0.01f);
        }
}

TEST_CASE("DFG: one definition: the runtime's fallback is the table gen_demo_hdr stores", "[dfg]") {
    // gen_demo_hdr stores dfg::table(kTableSize, kTableSamples) (rows in parallel, the same
    // values: tests/gen_demo_hdr/pipeline_test.cpp); the runtime integrates the same table.
    const auto table = make_dfg_table(verve::dfg::kTableSize, verve::dfg::kTableSamples);
    const std::vector<float> flat = verve::dfg::table(verve::dfg::kTableSize, verve::dfg::kTableSamples);
    REQUIRE(table.size() * 2 == flat.size());
    for (std::size_t i = 0; i < table.size(); ++i) {
        CHECK(table[i][0] == flat[2 * i]);
        CHECK(table[i][1] == flat[2 * i + 1]);
    }
}

TEST_CASE("DFG: the error of kTableSamples against 2^14 samples", "[dfg]") {
    // On an 8 x 8 subset of the 64 x 64 table's texel centres. Measured: 0.030 at n.v = 0.15,
    // r = 0.43 and 0.044 in the grazing column (n.v = 1/128), falling only as ~N^-0.75 with the
    // sample count (0.013 at 1024): GGX half-vector sampling wastes samples below the horizon at
    // grazing views. Sampling the visible normals (Heitz 2018) is the known remedy (docs/ibl.md).
    const std::uint32_t n = verve::dfg::kTableSize;
    double worst = 0, worst_grazing = 0;
    for (std::uint32_t y = 0; y < n; y += 9)
        for (std::uint32_t x = 0; x < n; x += 9) {
            const double nv = (x + 0.5) / n, r = (y + 0.5) / n;
            const auto a = verve::dfg::integrate(nv, r, verve::dfg::kTableSamples);
            const auto b = verve::dfg::integrate(nv, r, 1 << 14);
            const double e = std::max(std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]));
            (x == 0 ? worst_grazing : worst) = std::max(x == 0 ? worst_grazing : worst, e);
        }
    INFO("worst " << worst << ", grazing column " << worst_grazing);
    CHECK(worst < 0.035);
    CHECK(worst_grazing < 0.05);
}
