// The split-sum table against independent values.
#include <catch2/catch.hpp>

#include <cmath>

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
            if (y > 0 && x >= 4)
                CHECK(e[0] + e[1] <= table[x + 16 * (y - 1)][0] + table[x + 16 * (y - 1)][1] + 0.01f);
        }
}
