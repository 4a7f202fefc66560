// The LTC against the GGX lobe it stands for: the lobe integrates to the stored magnitude, and
// over rectangles a brute-force GGX integral matches the LTC polygon integral within the lobe
// error (which bounds it: |int_P (f - m D)| <= m E).
#include <catch2/catch.hpp>

#include "ray_hits.h"

#include <array>
#include <cmath>

#include "verve/ltc_fit/cell_stats.h"
#include "verve/ltc_fit/fit.h"
#include "verve/ltc_fit/fit_table.h"
#include "verve/ltc_fit/lobe_error.h"
#include "verve/ltc_fit/sequence.h"

using namespace verve::ltc_fit;
using verve::ltc_fit::test::hits;

namespace {

struct Quad {
    Vec3 corner, e1, e2;
};

}  // namespace

TEST_CASE("brute-force GGX over rectangles matches the LTC polygon integral within the lobe error",
          "[ltc_fit][polygon]") {
    const TableSettings table;
    const StatsSettings stats;
    struct Cell {
        double x, y;  // table coordinates
    };
    const std::array<Quad, 4> quads{{
        {{-0.5, -0.5, 1.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}},   // overhead
        {{-3.0, -1.0, 0.2}, {0.0, 2.0, 0.0}, {0.0, 0.0, 1.5}},   // a wall on the mirror side
        {{-1.5, -0.3, 0.05}, {1.2, 0.0, 0.0}, {0.0, 0.6, 0.4}},  // low, near the grazing mirror lobe
        {{1.0, -2.0, 0.3}, {1.5, 0.0, 0.0}, {0.0, 4.0, 1.0}},    // behind, on the view side
    }};
    for (const Cell c : {Cell{0.3, 0.3}, Cell{0.6, 0.7}, Cell{0.25, 0.9}, Cell{1.0, 0.5}}) {
        const double alpha = alpha_at(c.x, table);
        const Vec3 v = view_at(c.y, table);
        const std::array<LtcParams, 2> starts{LtcParams{}, small_alpha_guess(alpha, v)};
        const CellFit f = fit_cell(alpha, v, starts, false, table.fit);
        const double lobe_error = lobe_error_at(f.params, c.x, c.y, table, stats);
        const Ltc ltc(f.params);
        const GgxLobe lobe(alpha, v);

        // The LTC lobe over the upper hemisphere holds 1 - horizon energy of the magnitude; the
        // GGX lobe holds all of it. The gap is part of the lobe error.
        const double ref = integrate_moments(lobe, 1u << 16).magnitude;
        CHECK(f.magnitude == Approx(ref).epsilon(0.005));
        CHECK(std::fabs(f.magnitude * (1.0 - horizon_energy(f.params)) - ref) <= f.magnitude * lobe_error + 1e-3);

        for (const Quad& q : quads) {
            const std::array<Vec3, 4> corners{q.corner, q.corner + q.e1, q.corner + q.e1 + q.e2, q.corner + q.e2};
            const double by_ltc = f.magnitude * ltc.polygon_integral(corners);
            const std::uint32_t n = 1u << 17;
            double by_ggx = 0;
            for (std::uint32_t i = 0; i < n; ++i) {
                const auto [u1, u2] = hammersley(i, n);
                const Vec3 l = lobe.sample(u1, u2);
                if (hits(l, q.corner, q.e1, q.e2)) by_ggx += lobe.weight(l);
            }
            by_ggx /= n;
            INFO("cell (" << c.x << ", " << c.y << ") ltc " << by_ltc << " ggx " << by_ggx << " lobe error "
                          << lobe_error);
            CHECK(std::fabs(by_ltc - by_ggx) <= f.magnitude * lobe_error + 2e-3);
        }
    }
}
