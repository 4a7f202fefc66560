// Fitting the whole N x N table: the axes, their clamps, warm starts and parallelism.
//
// Axes (docs/formats/ltc.md; verve/formats/ltc.h): node (a, t), a, t in [0, N-1], at
//   perceptual roughness r = a / (N-1), GGX alpha = max(r^2, min_alpha), and
//   sqrt(1 - cos theta) = t / (N-1), theta clamped to at most max_theta_deg.
// The clamps (defaults below, documented in docs/ltc.md):
//   - min_alpha = 1e-4: alpha -> 0 is a delta lobe whose LTC is singular (m22 ~ 2 alpha -> 0);
//     1e-4 is below the second node's alpha at N <= 100 (r = 1/99 gives 1.02e-4), so only the
//     first column is clamped there, and keeps the matrix entries far inside float16's range.
//   - max_theta_deg = 89.5: at theta = 90 the view lies in the horizon (v.z = 0) and the GGX
//     terms 1/v.z are 0/0; 89.5 degrees is past the last-but-one node for N <= 128.
//
// Order and warm starts: row t = 0 (normal incidence) is fitted with the isotropic 1-entry fit
// from m22 = 2 alpha (the small-alpha limit, fit.h); every other cell starts from the better of
// its fitted neighbours below (a, t-1) and to the left (a-1, t) and small_alpha_guess(). Cells
// run as a wavefront over the anti-diagonals a + t = d: the cells of one diagonal depend only on
// the previous diagonal, so they run in parallel, and the table is the same whatever the number
// of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/ltc_fit/fit.h"

namespace verve::ltc_fit {

struct TableSettings {
    std::uint32_t size = 64;  // N, at least 2
    std::uint32_t jobs = 0;   // worker threads; 0: one per hardware thread
    double min_alpha = 1e-4;
    double max_theta_deg = 89.5;
    FitSettings fit;
};

// The axis maps at a continuous coordinate (x = a / (N-1), y = t / (N-1) in [0, 1]).
double alpha_at(double x, const TableSettings& s);
double cos_theta_at(double y, const TableSettings& s);
// The view direction (sin theta, 0, cos theta) at y.
Vec3 view_at(double y, const TableSettings& s);

struct TableFit {
    std::uint32_t size = 0;
    std::vector<CellFit> cells;        // N * N, index a + N * t
    std::vector<double> cell_seconds;  // wall time of each cell's fit (not deterministic)
};

// Fits every cell. Preconditions: 2 <= size; 0 < min_alpha <= 1; 0 < max_theta_deg < 90.
TableFit fit_table(const TableSettings& settings);

}  // namespace verve::ltc_fit
