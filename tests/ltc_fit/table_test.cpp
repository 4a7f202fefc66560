// The whole table: stiff cells, smoothness, magnitudes against a reference, determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "verve/ltc_fit/cell_stats.h"
#include "verve/ltc_fit/fit_table.h"
#include "verve/ltc_fit/lobe_error.h"

using namespace verve::ltc_fit;

namespace {

constexpr std::uint32_t kN = 32;

// One fit shared by the test cases of this file (about 2 s of CPU).
const TableFit& table() {
    static const TableFit fit = [] {
        TableSettings s;
        s.size = kN;
        return fit_table(s);
    }();
    return fit;
}

std::array<double, 6> channels(const CellFit& c) {
    return {c.params.m00, c.params.m20, c.params.m02, c.params.m22, c.magnitude, c.fresnel};
}

}  // namespace

// One test case for the whole 32 x 32 table, so that ctest (one process per test case) fits it
// once.
TEST_CASE("the fitted 32x32 table: stiff cells, normal incidence, smoothness, magnitudes", "[ltc_fit][table]") {
    const TableFit& f = table();
    const TableSettings s;
    // Stiff cells: a = 0, the last two rows, N.V = 1 and alpha = 1 are finite with det > 0.
    auto check = [&](std::uint32_t a, std::uint32_t t) {
        const CellFit& c = f.cells[a + kN * t];
        INFO("cell a=" << a << " t=" << t);
        for (double v : channels(c)) CHECK(std::isfinite(v));
        CHECK(Ltc::det(c.params) > 0);
        CHECK(c.magnitude > 0);
        CHECK(c.magnitude <= 1.0);
        CHECK(c.error < 1.0);  // a real fit, not a flat error of 2 with no overlap
    };
    for (std::uint32_t t = 0; t < kN; ++t) check(0, t);
    for (std::uint32_t a = 0; a < kN; ++a) {
        check(a, kN - 2);
        check(a, kN - 1);
        check(a, 0);
    }
    for (std::uint32_t t = 0; t < kN; ++t) check(kN - 1, t);

    // Normal incidence: isotropic, and m22 about 2 alpha for small alpha.
    for (std::uint32_t a = 0; a < kN; ++a) {
        const LtcParams& p = f.cells[a].params;
        CHECK(p.m00 == 1.0);
        CHECK(p.m20 == 0.0);
        CHECK(p.m02 == 0.0);
        const double alpha = alpha_at(a / (kN - 1.0), s);
        if (alpha < 0.05) CHECK(p.m22 / (2.0 * alpha) == Approx(1.0).margin(0.1));
    }

    // Smoothness: no cell sticks out of its neighbours. For each channel and axis, the amount by which a cell leaves
    // the interval spanned by its two neighbours' mean +- half their difference, relative to the channel's range. A
    // smooth function gives about h^2 |f''| / range; a jump gives the jump. m20 tilts the LTC's own horizon and is the
    // least determined entry (docs/ltc.md): its bound is looser. The magnitude has a real minimum just before grazing
    // (height-correlated Smith's albedo rises again as v.z -> 0), so it is checked against the reference instead (next
    // test case).
    const std::array<double, 6> bound{0.05, 0.2, 0.05, 0.05, 1.0, 0.05};
    for (int c = 0; c < 6; ++c) {
        if (c == 4) continue;
        double lo = 1e300, hi = -1e300;
        for (const CellFit& cell : f.cells) lo = std::min(lo, channels(cell)[c]), hi = std::max(hi, channels(cell)[c]);
        const double range = hi - lo;
        double worst = 0;
        for (std::uint32_t t = 0; t < kN; ++t) {
            for (std::uint32_t a = 0; a < kN; ++a) {
                for (int axis = 0; axis < 2; ++axis) {
                    const std::uint32_t k = axis == 0 ? a : t;
                    if (k == 0 || k + 1 == kN) continue;
                    const std::size_t i = a + kN * t, step = axis == 0 ? 1 : kN;
                    const double vm = channels(f.cells[i - step])[c], v0 = channels(f.cells[i])[c],
                                 vp = channels(f.cells[i + step])[c];
                    worst = std::max(worst, (std::fabs(v0 - 0.5 * (vm + vp)) - 0.5 * std::fabs(vp - vm)) / range);
                }
            }
        }
        INFO("channel " << c << " worst " << worst);
        CHECK(worst <= bound[c]);
    }
    // The fit's own lobe error is smooth too: no cell much worse than its neighbours.
    for (std::uint32_t t = 1; t + 1 < kN; ++t) {
        for (std::uint32_t a = 1; a + 1 < kN; ++a) {
            const std::size_t i = a + kN * t;
            const double e = f.cells[i].error;
            const double around =
                std::max({f.cells[i - 1].error, f.cells[i + 1].error, f.cells[i - kN].error, f.cells[i + kN].error});
            INFO("cell a=" << a << " t=" << t);
            CHECK(e <= 1.5 * around + 0.005);
        }
    }

    // Magnitudes within 0.5% of a high-sample reference below 78 degrees, 1.5% above.
    double worst_low = 0, worst_high = 0;
    for (std::uint32_t t = 0; t < kN; t += 3) {
        for (std::uint32_t a = 0; a < kN; a += 3) {
            const double y = t / (kN - 1.0);
            const GgxLobe lobe(alpha_at(a / (kN - 1.0), s), view_at(y, s));
            const double ref = integrate_moments(lobe, 1u << 15).magnitude;
            const double e = std::fabs(f.cells[a + kN * t].magnitude - ref) / ref;
            const bool high = std::acos(1.0 - y * y) * 180.0 / kPi >= 78.0;
            (high ? worst_high : worst_low) = std::max(high ? worst_high : worst_low, e);
        }
    }
    INFO("worst below 78: " << worst_low << ", above: " << worst_high);
    CHECK(worst_low < 0.005);
    CHECK(worst_high < 0.015);
}

TEST_CASE("the table is the same whatever the number of threads", "[ltc_fit][table]") {
    TableSettings s;
    s.size = 8;
    s.jobs = 1;
    const TableFit one = fit_table(s);
    s.jobs = 3;
    const TableFit three = fit_table(s);
    REQUIRE(one.cells.size() == three.cells.size());
    for (std::size_t i = 0; i < one.cells.size(); ++i) {
        const auto x = channels(one.cells[i]), y = channels(three.cells[i]);
        CHECK(std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0);
    }
}
