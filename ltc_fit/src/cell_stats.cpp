// Independent quality measures of a fitted table; see cell_stats.h.
#include "verve/ltc_fit/cell_stats.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cassert>
#include <cmath>

#include "verve/ltc_fit/lobe_error.h"

namespace verve::ltc_fit {
namespace {

// The reference point set's rotation: any value far from the fit's 0 works.
constexpr double kReferenceShift = 0.3183098861837907;  // 1/pi

LtcParams lerp(const LtcParams& p, const LtcParams& q, double t) {
    return {p.m00 + t * (q.m00 - p.m00), p.m20 + t * (q.m20 - p.m20), p.m02 + t * (q.m02 - p.m02),
            p.m22 + t * (q.m22 - p.m22)};
}

}  // namespace

double lobe_error_at(const LtcParams& p, double x, double y, const TableSettings& table,
                     const StatsSettings& settings) {
    if (!Ltc::valid(p)) return 2.0;
    const GgxLobe lobe(alpha_at(x, table), view_at(y, table));
    const Moments mom = integrate_moments(lobe, settings.moment_samples);
    return LobeError(lobe, mom.magnitude, settings.samples, kReferenceShift)(p);
}

std::vector<CellQuality> evaluate_cells(std::span<const LtcParams> params, std::span<const double> magnitude,
                                        const TableSettings& table, const StatsSettings& settings) {
    const std::uint32_t n = table.size;
    assert(params.size() == std::size_t{n} * n && magnitude.size() == params.size());
    std::vector<CellQuality> out(params.size());
    const int jobs = settings.jobs == 0 ? tbb::this_task_arena::max_concurrency() : static_cast<int>(settings.jobs);
    // An arena of its own, never a process-wide tbb::global_control: a library call must not change
    // the threads of the program around it. (TBB grants at most one thread per hardware thread.)
    tbb::task_arena arena(jobs);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 8), [&](const auto& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const std::uint32_t a = static_cast<std::uint32_t>(i % n), t = static_cast<std::uint32_t>(i / n);
                const double x = static_cast<double>(a) / (n - 1), y = static_cast<double>(t) / (n - 1);
                const GgxLobe lobe(alpha_at(x, table), view_at(y, table));
                const Moments ref = integrate_moments(lobe, settings.moment_samples);
                CellQuality& q = out[i];
                q.magnitude_ref = ref.magnitude;
                q.magnitude_error = (magnitude[i] - ref.magnitude) / ref.magnitude;
                q.horizon_energy = horizon_energy(params[i]);
                q.lobe_error_node = Ltc::valid(params[i])
                                        ? LobeError(lobe, ref.magnitude, settings.samples, kReferenceShift)(params[i])
                                        : 2.0;
                if (a + 1 < n && t + 1 < n) {
                    const LtcParams mid =
                        lerp(lerp(params[i], params[i + 1], 0.5), lerp(params[i + n], params[i + n + 1], 0.5), 0.5);
                    q.lobe_error_mid = lobe_error_at(mid, (a + 0.5) / (n - 1), (t + 0.5) / (n - 1), table, settings);
                }
            }
        });
    });
    return out;
}

}  // namespace verve::ltc_fit
