// One cell's fit with NLopt; see fit.h.
#include "verve/ltc_fit/fit.h"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "verve/ltc_fit/lobe_error.h"

namespace verve::ltc_fit {
namespace {

struct Objective {
    const LobeError* error;
    bool isotropic;
    std::uint32_t evals = 0;
};

LtcParams to_params(const double* x, bool isotropic) {
    if (isotropic) return {1.0, 0.0, 0.0, x[0]};
    return {x[0], x[1], x[2], x[3]};
}

double objective(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
    auto* o = static_cast<Objective*>(data);
    ++o->evals;
    const LtcParams p = to_params(x, o->isotropic);
    const double det = Ltc::det(p);
    // Keep the simplex out of singular and mirrored matrices: any valid LTC has E <= 2, so a
    // value above 10 that grows with the violation pushes it back.
    if (!(det > 1e-300) || !std::isfinite(det)) return 10.0 + std::fabs(det);
    return (*o->error)(p);
}

}  // namespace

LtcParams small_alpha_guess(double alpha, Vec3 v) {
    const double c = v.z, s = v.x;
    return {c * c, -2.0 * alpha * s * c, s * c, 2.0 * alpha * c * c};
}

namespace {

// One local optimisation from `start`; returns the best point found (the start itself if
// NLopt fails) and adds the evaluations it took to `evals`.
LtcParams optimise(const LobeError& error, const LtcParams& start, bool isotropic, const FitSettings& settings,
                   std::uint32_t& evals) {
    Objective obj{&error, isotropic};
    const unsigned dim = isotropic ? 1 : 4;
    std::array<double, 4> x{};
    if (isotropic) {
        x[0] = start.m22;
    } else {
        x = {start.m00, start.m20, start.m02, start.m22};
    }
    // Initial simplex: a tenth of each entry's magnitude, with a floor tied to the lobe's own
    // scale (m22 ~ 2 alpha near normal incidence) so that entries starting at 0 can move.
    std::array<double, 4> step{};
    const double floor = std::max(1e-6, 0.05 * std::fabs(x[dim - 1]));
    for (unsigned i = 0; i < dim; ++i) step[i] = std::max(floor, 0.1 * std::fabs(x[i]));

    const nlopt_algorithm algorithm = settings.optimizer == Optimizer::Subplex  ? NLOPT_LN_SBPLX
                                      : settings.optimizer == Optimizer::Bobyqa ? NLOPT_LN_BOBYQA
                                                                                : NLOPT_LN_NELDERMEAD;
    nlopt_opt opt = nlopt_create(algorithm, dim);
    double best = 0;
    nlopt_result rc = NLOPT_FAILURE;
    if (opt) {
        nlopt_set_min_objective(opt, objective, &obj);
        nlopt_set_initial_step(opt, step.data());
        nlopt_set_xtol_rel(opt, settings.xtol_rel);
        nlopt_set_maxeval(opt, static_cast<int>(settings.max_evals));
        rc = nlopt_optimize(opt, x.data(), &best);
        nlopt_destroy(opt);
    }
    evals += obj.evals;
    const LtcParams out = to_params(x.data(), isotropic);
    // NLopt returns its best point even when it stops on a limit (rc > 0) or a roundoff
    // limit; on any failure, or if the best point is somehow not a valid LTC, keep the start.
    if ((rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED) || !Ltc::valid(out)) return start;
    return out;
}

}  // namespace

CellFit fit_cell(double alpha, Vec3 v, std::span<const LtcParams> starts, bool isotropic, const FitSettings& settings) {
    assert(!starts.empty());
    const GgxLobe lobe(alpha, v);
    const Moments mom = integrate_moments(lobe, settings.moment_samples);
    const LobeError error(lobe, mom.magnitude, settings.samples);

    // Rank the valid starts by their error (a stable order: the first of equals wins, so the
    // choice is deterministic), then optimise from the best `settings.restarts` of them.
    struct Ranked {
        double error;
        LtcParams p;
    };
    std::array<Ranked, 8> ranked{};
    std::size_t count = 0;
    for (const LtcParams& p : starts) {
        if (!Ltc::valid(p) || count == ranked.size()) continue;
        ranked[count++] = {error(p), p};
    }
    assert(count > 0);
    std::stable_sort(ranked.begin(), ranked.begin() + count,
                     [](const Ranked& x, const Ranked& y) { return x.error < y.error; });

    CellFit out;
    out.error = 1e300;
    const std::size_t runs = std::min<std::size_t>(count, std::max<std::uint32_t>(1, settings.restarts));
    for (std::size_t k = 0; k < runs; ++k) {
        const LtcParams p = optimise(error, ranked[k].p, isotropic, settings, out.evals);
        const double e = error(p);
        if (e < out.error) out.params = p, out.error = e;
    }
    out.magnitude = mom.magnitude;
    out.fresnel = mom.fresnel;
    return out;
}

}  // namespace verve::ltc_fit
