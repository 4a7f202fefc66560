// Fitted cells to ltc.bin tables; see tables.h.
#include "verve/ltc_fit/tables.h"

#include <cassert>
#include <cmath>

#include "verve/formats/half.h"
#include "verve/ltc_fit/sphere_form_factor.h"

namespace verve::ltc_fit {
namespace {

float store(double v, bool half) {
    const float f = static_cast<float>(v);
    return half ? fmt::half_to_float(fmt::float_to_half(f)) : f;
}

}  // namespace

ltc::Tables make_tables(const TableFit& fit, const TableSettings& settings, bool half,
                        std::span<const CellQuality> quality) {
    const std::uint32_t n = fit.size;
    assert(fit.cells.size() == std::size_t{n} * n);
    ltc::Tables t;
    t.size = n;
    t.encoding = half ? ltc::Encoding::Float16 : ltc::Encoding::Float32;
    t.min_alpha = static_cast<float>(settings.min_alpha);
    t.max_theta_deg = static_cast<float>(settings.max_theta_deg);
    t.ltc1.resize(fit.cells.size());
    t.ltc2.resize(fit.cells.size());
    for (std::uint32_t tt = 0; tt < n; ++tt) {
        for (std::uint32_t a = 0; a < n; ++a) {
            const std::size_t i = a + std::size_t{n} * tt;
            const CellFit& c = fit.cells[i];
            t.ltc1[i] = {store(c.params.m00, half), store(c.params.m20, half), store(c.params.m02, half),
                         store(c.params.m22, half)};
            // The form factor channel has its own axes: x = z * 0.5 + 0.5, y = |F|.
            const double z = 2.0 * a / (n - 1) - 1.0, len = static_cast<double>(tt) / (n - 1);
            t.ltc2[i] = {store(c.magnitude, half), store(c.fresnel, half),
                         store(sphere_form_factor_ratio(z, len), half), 0.0f};
        }
    }
    if (!quality.empty()) {
        assert(quality.size() == fit.cells.size());
        t.stats.resize(quality.size());
        for (std::size_t i = 0; i < quality.size(); ++i) {
            const CellQuality& q = quality[i];
            t.stats[i] = {static_cast<float>(q.lobe_error_node), static_cast<float>(q.lobe_error_mid),
                          static_cast<float>(std::fabs(q.magnitude_error)), static_cast<float>(q.horizon_energy)};
        }
    }
    return t;
}

std::vector<LtcParams> stored_params(const ltc::Tables& tables) {
    std::vector<LtcParams> out;
    out.reserve(tables.ltc1.size());
    for (const auto& m : tables.ltc1) out.push_back({m[0], m[1], m[2], m[3]});
    return out;
}

std::vector<double> stored_magnitudes(const ltc::Tables& tables) {
    std::vector<double> out;
    out.reserve(tables.ltc2.size());
    for (const auto& m : tables.ltc2) out.push_back(m[0]);
    return out;
}

}  // namespace verve::ltc_fit
