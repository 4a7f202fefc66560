// The quality of a fitted table, cell by cell, measured independently of the fit: lobe errors
// with a reference point set (more points, another rotation than the fit's), at the nodes and at
// the cell midpoints as the GPU's bilinear filter reconstructs them, and the magnitude against a
// high-sample reference.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "verve/ltc_fit/fit_table.h"

namespace verve::ltc_fit {

struct StatsSettings {
    std::uint32_t samples = 4096;          // lobe-error samples per technique
    std::uint32_t moment_samples = 16384;  // reference magnitude samples
    std::uint32_t jobs = 0;                // 0: one per hardware thread
};

struct CellQuality {
    double lobe_error_node = 0;
    // At the midpoint (a + 1/2, t + 1/2) of the cell whose lower corner is the node, with the
    // four corners' entries interpolated bilinearly; 0 on the last row and column (no cell).
    double lobe_error_mid = 0;
    double magnitude_ref = 0;    // reference magnitude at the node
    double magnitude_error = 0;  // (stored - reference) / reference
    double horizon_energy = 0;   // the node LTC's energy below the horizon
};

// Evaluates `params` and `magnitude` (N * N each, index a + N * t; as stored, e.g. after
// rounding to float16) on the axes of `table`. Deterministic whatever `jobs` is.
std::vector<CellQuality> evaluate_cells(std::span<const LtcParams> params, std::span<const double> magnitude,
                                        const TableSettings& table, const StatsSettings& settings);

// Lobe error of `p` at the continuous table coordinate (x, y) in [0, 1]^2, with its own
// reference magnitude. A p that is not a valid LTC has error 2, the metric's maximum.
double lobe_error_at(const LtcParams& p, double x, double y, const TableSettings& table, const StatsSettings& settings);

}  // namespace verve::ltc_fit
