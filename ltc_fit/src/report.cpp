// The --report JSON; see report.h.
#include "verve/ltc_fit/report.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace verve::ltc_fit {
namespace {

// Issue 7's measurement of the published tables (median lobe error at the nodes).
constexpr std::array<double, 4> kThetaEdges{0, 45, 70, 80};
constexpr std::array<double, 4> kThetaEnds{45, 70, 80, 88};
constexpr std::array<double, 3> kRoughLo{0.0, 0.2, 0.6};
constexpr std::array<double, 3> kRoughHi{0.2, 0.6, 1.0 + 1e-9};
constexpr double kPublished[4][3] = {
    {0.001, 0.030, 0.039}, {0.009, 0.164, 0.138}, {0.024, 0.387, 0.188}, {0.061, 0.577, 0.231}};
// The same tables (as three.js ships them) measured by this report's reference at 4096 samples
// per technique, on their own alpha clamp 1e-5: `scripts/bench/ltc --published` (docs/ltc.md).
// Nodes, then cell midpoints.
constexpr double kPublishedMeasured[2][4][3] = {
    {{0.0014, 0.0308, 0.0477}, {0.0126, 0.1678, 0.1628}, {0.0358, 0.3940, 0.2185}, {0.0831, 0.5675, 0.2630}},
    {{0.0088, 0.0319, 0.0483}, {0.0319, 0.1673, 0.1599}, {0.0901, 0.3835, 0.2155}, {0.2777, 0.5706, 0.2623}}};

double theta_deg(double y) {
    return std::acos(std::clamp(1.0 - y * y, -1.0, 1.0)) * 180.0 / kPi;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + m, v.end());
    const double hi = v[m];
    if (v.size() % 2) return hi;
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

int band_of(double x, double y, std::size_t& tb, std::size_t& rb) {
    const double th = theta_deg(y);
    for (tb = 0; tb < 4; ++tb)
        if (th >= kThetaEdges[tb] && th < kThetaEnds[tb]) break;
    for (rb = 0; rb < 3; ++rb)
        if (x >= kRoughLo[rb] && x < kRoughHi[rb]) break;
    return tb < 4 && rb < 3;
}

}  // namespace

std::vector<Band> band_medians(std::span<const CellQuality> quality, std::uint32_t n) {
    std::vector<std::vector<double>> node(12), mid(12);
    for (std::uint32_t t = 0; t < n; ++t) {
        for (std::uint32_t a = 0; a < n; ++a) {
            const CellQuality& q = quality[a + std::size_t{n} * t];
            std::size_t tb, rb;
            if (band_of(a / (n - 1.0), t / (n - 1.0), tb, rb)) node[tb * 3 + rb].push_back(q.lobe_error_node);
            if (a + 1 < n && t + 1 < n && band_of((a + 0.5) / (n - 1.0), (t + 0.5) / (n - 1.0), tb, rb))
                mid[tb * 3 + rb].push_back(q.lobe_error_mid);
        }
    }
    std::vector<Band> out;
    for (std::size_t tb = 0; tb < 4; ++tb) {
        for (std::size_t rb = 0; rb < 3; ++rb) {
            Band b{kThetaEdges[tb],
                   kThetaEnds[tb],
                   kRoughLo[rb],
                   std::min(1.0, kRoughHi[rb]),
                   kPublished[tb][rb],
                   kPublishedMeasured[0][tb][rb],
                   kPublishedMeasured[1][tb][rb]};
            b.nodes = node[tb * 3 + rb].size();
            b.mids = mid[tb * 3 + rb].size();
            b.node_median = median(node[tb * 3 + rb]);
            b.mid_median = median(mid[tb * 3 + rb]);
            out.push_back(b);
        }
    }
    return out;
}

std::array<double, 2> magnitude_error_split(std::span<const CellQuality> quality, std::uint32_t n) {
    std::array<double, 2> out{0, 0};
    for (std::uint32_t t = 0; t < n; ++t)
        for (std::uint32_t a = 0; a < n; ++a) {
            const double e = std::fabs(quality[a + std::size_t{n} * t].magnitude_error);
            double& slot = out[theta_deg(t / (n - 1.0)) < 78.0 ? 0 : 1];
            slot = std::max(slot, e);
        }
    return out;
}

namespace {

nlohmann::json bands_json(std::span<const CellQuality> quality, std::uint32_t n) {
    nlohmann::json out = nlohmann::json::array();
    for (const Band& b : band_medians(quality, n)) {
        out.push_back({{"theta_deg", {b.theta_lo, b.theta_hi}},
                       {"roughness", {b.r_lo, b.r_hi}},
                       {"published_node_median", b.published},
                       {"node_median", b.node_median},
                       {"mid_median", b.mid_median},
                       {"node_ratio", b.node_median / b.published},
                       {"published_measured_node_median", b.published_node},
                       {"published_measured_mid_median", b.published_mid},
                       {"node_ratio_measured", b.node_median / b.published_node},
                       {"mid_ratio_measured", b.mid_median / b.published_mid},
                       {"nodes", b.nodes},
                       {"mids", b.mids}});
    }
    return out;
}

}  // namespace

std::string report_json(const ReportInput& in) {
    const TableSettings& s = *in.settings;
    const std::uint32_t n = s.size;
    nlohmann::json j;
    j["format"] = "verve-ltc-fit-report";
    j["version"] = 1;
    j["settings"] = {{"size", n},
                     {"encoding", in.quality_float.empty() ? "float32" : "float16"},
                     {"min_alpha", s.min_alpha},
                     {"max_theta_deg", s.max_theta_deg},
                     {"fit_samples", s.fit.samples},
                     {"fit_max_evals", s.fit.max_evals},
                     {"fit_xtol_rel", s.fit.xtol_rel},
                     {"fit_moment_samples", s.fit.moment_samples},
                     {"fit_restarts", s.fit.restarts},
                     {"reference_samples", in.stats->samples},
                     {"reference_moment_samples", in.stats->moment_samples}};
    const auto mag = magnitude_error_split(in.quality, n);
    double sum_cells = 0;
    std::uint64_t evals = 0;
    for (std::size_t i = 0; i < in.fit->cells.size(); ++i) {
        sum_cells += in.fit->cell_seconds[i];
        evals += in.fit->cells[i].evals;
    }
    j["summary"] = {{"bands", bands_json(in.quality, n)},
                    {"magnitude_max_abs_error_below_78deg", mag[0]},
                    {"magnitude_max_abs_error_from_78deg", mag[1]},
                    {"objective_evaluations", evals},
                    {"fit_seconds", in.fit_seconds},
                    {"fit_cpu_seconds", in.fit_cpu_seconds},
                    {"fit_cells_seconds", sum_cells},
                    {"stats_seconds", in.stats_seconds}};
    if (!in.quality_float.empty()) j["summary"]["bands_float32"] = bands_json(in.quality_float, n);
    nlohmann::json cells = nlohmann::json::array();
    for (std::uint32_t t = 0; t < n; ++t) {
        for (std::uint32_t a = 0; a < n; ++a) {
            const std::size_t i = a + std::size_t{n} * t;
            const CellQuality& q = in.quality[i];
            const CellFit& c = in.fit->cells[i];
            const double x = a / (n - 1.0), y = t / (n - 1.0);
            const auto& m = in.tables->ltc1[i];
            cells.push_back({{"a", a},
                             {"t", t},
                             {"roughness", x},
                             {"alpha", alpha_at(x, s)},
                             {"theta_deg", std::acos(cos_theta_at(y, s)) * 180.0 / kPi},
                             {"ltc1", {m[0], m[1], m[2], m[3]}},
                             {"magnitude", in.tables->ltc2[i][0]},
                             {"fresnel", in.tables->ltc2[i][1]},
                             {"lobe_error_node", q.lobe_error_node},
                             {"lobe_error_mid", q.lobe_error_mid},
                             {"magnitude_ref", q.magnitude_ref},
                             {"magnitude_error", q.magnitude_error},
                             {"horizon_energy", q.horizon_energy},
                             {"fit_objective", c.error},
                             {"fit_evals", c.evals},
                             {"fit_ms", in.fit->cell_seconds[i] * 1e3}});
        }
    }
    j["cells"] = std::move(cells);
    return j.dump(1) + "\n";
}

}  // namespace verve::ltc_fit
