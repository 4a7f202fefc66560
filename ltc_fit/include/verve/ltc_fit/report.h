// The --report of ltc_fit: per-cell quality, banded medians beside the published tables', and
// timings, as JSON (docs/ltc.md describes every key).
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "verve/formats/ltc.h"
#include "verve/ltc_fit/cell_stats.h"
#include "verve/ltc_fit/fit_table.h"

namespace verve::ltc_fit {

// One band of the comparison table of issue 7: view angles [theta_lo, theta_hi) degrees and
// perceptual roughness [r_lo, r_hi).
struct Band {
    double theta_lo, theta_hi, r_lo, r_hi;
    double published;  // issue 7's figure for the published (2017 reference fitter) tables' node median
    // The published tables measured by this report's reference (scripts/bench/ltc --published):
    // node and cell-midpoint medians.
    double published_node, published_mid;
    std::size_t nodes = 0, mids = 0;
    double node_median = 0, mid_median = 0;
};

// The 4 x 3 bands (theta 0-45, 45-70, 70-80, 80-88; r < 0.2, 0.2-0.6, >= 0.6) with the medians
// of `quality`. A node or midpoint is in the band of its own (unclamped) coordinates; nodes past
// 88 degrees are in none.
std::vector<Band> band_medians(std::span<const CellQuality> quality, std::uint32_t size);

// The largest |magnitude error| of the nodes below and at or above 78 degrees.
std::array<double, 2> magnitude_error_split(std::span<const CellQuality> quality, std::uint32_t size);

struct ReportInput {
    const TableSettings* settings = nullptr;
    const StatsSettings* stats = nullptr;
    const TableFit* fit = nullptr;
    const ltc::Tables* tables = nullptr;
    std::span<const CellQuality> quality;                            // of the stored values
    std::span<const CellQuality> quality_float;                      // of the unrounded values, with --half only
    double fit_seconds = 0, fit_cpu_seconds = 0, stats_seconds = 0;  // wall, process CPU, wall
};

// The report as pretty-printed JSON. Deterministic except the keys named *seconds* and
// *_ms, which are wall times.
std::string report_json(const ReportInput& in);

}  // namespace verve::ltc_fit
