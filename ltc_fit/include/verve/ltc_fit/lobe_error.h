// The integrals of one table cell: the GGX lobe's moments (magnitude, Fresnel) and the lobe
// error of an LTC against it.
//
// Lobe error (the metric of the fit and of the report): the relative L1 distance between the
// normalised cosine-weighted GGX lobe and the LTC density over the whole sphere,
//   E = integral over S^2 of | f(l) / m - D(l) | dl,   f = GGX eval (ggx.h), m = integral of f,
// in [0, 2]. Since |integral_P (f - m D)| <= m E for every polygon P, E bounds the LTC's shading
// error over any light, relative to the albedo m. Energy of D below the horizon counts in E.
//
// The integral is estimated with multiple importance sampling [Veach and Guibas 1995, "Optimally
// Combining Sampling Techniques for Monte Carlo Rendering"], balance heuristic, n samples from
// each of two techniques: the GGX visible-normal sampling (which reaches the GGX tails, where
// the LTC has no samples) and the LTC's own sampling (which reaches where the LTC puts energy the
// GGX lobe does not, including below the horizon):
//   E ~ sum over both sets of |f/m - D|(x) / (n (p_ggx(x) + D(x))).
// Points are a shifted Hammersley set (sequence.h): the estimate is a deterministic, smooth
// function of the LTC's parameters, which is what a derivative-free optimiser needs.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/ltc_fit/ggx.h"
#include "verve/ltc_fit/ltc.h"

namespace verve::ltc_fit {

// The directional albedo (magnitude) and the Fresnel moment of a GGX lobe:
//   magnitude = integral of f(l) dl,  fresnel = integral of f(l) (1 - v.h)^5 dl,
// so that with Schlick's Fresnel F = F0 + (1 - F0)(1 - v.h)^5 the lobe's albedo is
// F0 * magnitude + (1 - F0) * fresnel. Estimated with `samples` visible-normal samples: the
// weight G2/G1 is bounded by 1, so the estimate reaches the grazing tails without a bias.
struct Moments {
    double magnitude = 0;
    double fresnel = 0;
};
Moments integrate_moments(const GgxLobe& lobe, std::uint32_t samples);

// The fraction of an LTC's energy below the horizon (z < 0). Closed form: the horizon maps
// back to a plane through the origin in the cosine's frame, which cuts a lune of the hemisphere
// whose dihedral angle g has cos g = m00 / sqrt(m00^2 + m20^2); by Lambert's formula the
// cosine-weighted lune holds (1 - cos g) / 2.
double horizon_energy(const LtcParams& p);

// The lobe error estimator of one cell. Construction precomputes the GGX samples; evaluation
// reuses them, so one object serves every iteration of a fit. Thread-compatible: const methods
// may run concurrently.
class LobeError {
  public:
    // Preconditions: magnitude > 0 (integrate_moments of the same lobe), samples >= 1.
    // `shift` selects the point set's rotation (0 for the fit, other values for references
    // independent of the fit's points).
    LobeError(const GgxLobe& lobe, double magnitude, std::uint32_t samples, double shift = 0);

    // E for the LTC (see the file comment). Precondition: Ltc::valid(p).
    double operator()(const LtcParams& p) const;

    std::uint32_t samples() const { return n_; }

  private:
    struct GgxSample {
        Vec3 l;
        double f_over_m;  // f(l) / m
        double pdf;       // p_ggx(l)
    };
    GgxLobe lobe_;
    double inv_m_;
    std::uint32_t n_;
    std::vector<GgxSample> ggx_;
    std::vector<Vec3> cosine_;  // cosine-distributed points, mapped by each LTC in turn
};

}  // namespace verve::ltc_fit
