// Fitting one cell: the LTC that minimises the lobe error (lobe_error.h) against a GGX lobe.
//
// All four free entries of M^-1 / m11 are optimised (ltc.h), unlike the reference fitter of
// [HDHN16], which fixes the lobe's frame to the lobe's average direction and optimises three.
// The optimiser is NLopt's Nelder-Mead simplex [Nelder and Mead 1965] (a derivative-free local
// method: the lobe error has kinks where |f/m - D| changes sign, and a warm start from the
// neighbouring cell puts the simplex in the right basin, so no global search is needed).
// Invalid matrices (det <= 0) get an objective above any valid one.
#pragma once

#include <cstdint>
#include <span>

#include "verve/ltc_fit/ggx.h"
#include "verve/ltc_fit/ltc.h"

namespace verve::ltc_fit {

// NLopt's local derivative-free methods that suit the fit (docs/ltc.md compares them).
enum class Optimizer { NelderMead, Subplex, Bobyqa };

struct FitSettings {
    Optimizer optimizer = Optimizer::NelderMead;
    std::uint32_t samples = 256;          // error-integral samples per technique (lobe_error.h)
    std::uint32_t max_evals = 400;        // objective evaluations per cell
    double xtol_rel = 1e-5;               // stop when a simplex step changes every entry less than this
    std::uint32_t moment_samples = 4096;  // samples of the magnitude and Fresnel integrals
    std::uint32_t restarts = 1;           // local optimisations, from the best starts (at most 8 starts)
};

struct CellFit {
    LtcParams params;
    double magnitude = 0;
    double fresnel = 0;
    double error = 0;  // the fit's own estimate of the lobe error (its objective)
    std::uint32_t evals = 0;
};

// The LTC of the small-alpha limit: for alpha -> 0 the lobe is centred on the mirror direction
// R = (-sin theta, 0, cos theta), and a microfacet normal tilted by d (small) reflects to a
// direction tilted by 2d in the plane of incidence and by 2d cos(theta) across it (l = 2 (v.h) h
// - v). Near the normal GGX's slopes have the density 1 / (pi a^2 (1 + |m|^2/a^2)^2), the same
// law as the tangent-plane coordinates of a cosine lobe, so the lobe is the cosine carried by
//   M = [2 alpha T | 2 alpha cos(theta) Y | R],  T = (cos theta, 0, sin theta),
// whose normalised inverse is (m00, m20, m02, m22) = (c^2, -2 alpha s c, s c, 2 alpha c^2) with
// c = cos theta, s = sin theta. At theta = 0 it gives m22 = 2 alpha, the table's first row.
LtcParams small_alpha_guess(double alpha, Vec3 v);

// Fits the cell (alpha, v) from `starts` (1 to 8; invalid ones are skipped, at least one must be
// valid): the local optimiser runs from the `settings.restarts` starts of lowest lobe error and
// the best result is kept. With `isotropic` only m22 is optimised and m00 = 1, m02 = m20 = 0 are kept:
// the exact symmetry of the lobe at normal incidence, which a 4-entry fit would break with
// quadrature noise. Preconditions: alpha > 0, v unit with v.z > 0.
CellFit fit_cell(double alpha, Vec3 v, std::span<const LtcParams> starts, bool isotropic, const FitSettings& settings);

}  // namespace verve::ltc_fit
