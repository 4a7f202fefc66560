// The whole table's fit; see fit_table.h.
#include "verve/ltc_fit/fit_table.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>

namespace verve::ltc_fit {

double alpha_at(double x, const TableSettings& s) {
    return std::max(s.min_alpha, x * x);
}

double cos_theta_at(double y, const TableSettings& s) {
    const double c = 1.0 - y * y;
    return std::max(c, std::cos(s.max_theta_deg * kPi / 180.0));
}

Vec3 view_at(double y, const TableSettings& s) {
    const double c = cos_theta_at(y, s);
    return {std::sqrt(std::max(0.0, 1.0 - c * c)), 0.0, c};
}

namespace {

// Fits cell (a, t) from the cells below (a, t-1) and to the left (a-1, t), already fitted.
void fit_one(std::uint32_t a, std::uint32_t t, const TableSettings& s, TableFit& out) {
    const std::uint32_t n = s.size;
    const auto t0 = std::chrono::steady_clock::now();
    const double alpha = alpha_at(static_cast<double>(a) / (n - 1), s);
    const Vec3 v = view_at(static_cast<double>(t) / (n - 1), s);
    // Candidates: the neighbours' results (warm starts) and the small-alpha limit, for thin
    // lobes that move more from one node to the next than their own width (a warm start then
    // has no overlap with the lobe, a flat error of 2, and the simplex would not move).
    std::array<LtcParams, 3> starts{};
    std::size_t k = 0;
    if (t > 0) starts[k++] = out.cells[a + n * (t - 1)].params;
    if (a > 0 && t > 0) starts[k++] = out.cells[a - 1 + n * t].params;
    starts[k++] = small_alpha_guess(alpha, v);
    const CellFit fit = fit_cell(alpha, v, std::span<const LtcParams>(starts.data(), k), t == 0, s.fit);
    const auto t1 = std::chrono::steady_clock::now();
    out.cells[a + n * t] = fit;
    out.cell_seconds[a + n * t] = std::chrono::duration<double>(t1 - t0).count();
}

}  // namespace

TableFit fit_table(const TableSettings& s) {
    assert(s.size >= 2);
    const std::uint32_t n = s.size;
    TableFit out;
    out.size = n;
    out.cells.resize(std::size_t{n} * n);
    out.cell_seconds.resize(out.cells.size());
    const int jobs = s.jobs == 0 ? tbb::this_task_arena::max_concurrency() : static_cast<int>(s.jobs);
    // An arena of its own, never a process-wide tbb::global_control: a library call must not change
    // the threads of the program around it. (TBB grants at most one thread per hardware thread.)
    tbb::task_arena arena(jobs);
    arena.execute([&] {
        // A wavefront over the anti-diagonals a + t = d: every cell of one diagonal depends only
        // on the previous one, so a diagonal's cells run in parallel and the result does not
        // depend on the thread count.
        for (std::uint32_t d = 0; d + 1 < 2 * n; ++d) {
            const std::uint32_t a_lo = d < n ? 0 : d - (n - 1), a_hi = std::min(d, n - 1);
            tbb::parallel_for(tbb::blocked_range<std::uint32_t>(a_lo, a_hi + 1, 1),
                              [&](const tbb::blocked_range<std::uint32_t>& r) {
                                  for (std::uint32_t a = r.begin(); a != r.end(); ++a) fit_one(a, d - a, s, out);
                              });
        }
    });
    return out;
}

}  // namespace verve::ltc_fit
