// The isotropic GGX microfacet BRDF with height-correlated Smith masking-shadowing, the lobe
// that the LTC tables approximate.
//
// References:
//   [WMLT07] Walter, Marschner, Li, Torrance, "Microfacet Models for Refraction through Rough
//            Surfaces", EGSR 2007: the GGX distribution D (eq. 33).
//   [H14]    Heitz, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
//            JCGT 3(2) 2014: Lambda of GGX (eq. 72), the height-correlated G2 (eq. 99).
//   [H18]    Heitz, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4) 2018.
//
// Conventions: the shading frame has the normal on +z; every direction is a unit vector; the
// view direction points away from the surface and lies in the xz-plane with v.x >= 0, v.z > 0
// (the frame the LTC shader builds, docs/formats/ltc.md). No Fresnel factor (F = 1): the
// tables carry Fresnel separately (see table.h).
#pragma once

#include "verve/ltc_fit/vec3.h"

namespace verve::ltc_fit {

// GGX normal distribution D(h) [WMLT07 eq. 33], per steradian of microfacet normal.
// Precondition: alpha > 0, h unit. Returns 0 for h.z <= 0.
double ggx_d(double alpha, Vec3 h);

// Smith Lambda of GGX for a direction w [H14 eq. 72]. Precondition: alpha > 0, w.z > 0.
double ggx_lambda(double alpha, Vec3 w);

// Height-correlated Smith G2(v, l) = 1 / (1 + Lambda(v) + Lambda(l)) [H14 eq. 99]; 0 when
// l.z <= 0. Precondition: v.z > 0.
double ggx_g2(double alpha, Vec3 v, Vec3 l);

// One GGX lobe: the fixed (alpha, v) of a table cell with the view-dependent terms cached.
class GgxLobe {
  public:
    // Preconditions: alpha > 0; v unit with v.z > 0.
    GgxLobe(double alpha, Vec3 v);

    double alpha() const { return alpha_; }
    Vec3 view() const { return v_; }

    // The cosine-weighted BRDF f(v, l) * max(0, l.z) = D(h) G2(v, l) / (4 v.z), in 1/sr.
    // 0 below the horizon (l.z <= 0).
    double eval(Vec3 l) const;

    // Density (1/sr) with which sample() produces l: the distribution of visible normals
    // reflected about h [H18 eq. 3 and the reflection Jacobian 1/(4 v.h)]:
    //   pdf(l) = G1(v) D(h) / (4 v.z),  h = normalize(v + l).
    // It integrates to 1 over the whole sphere (reflections can go below the horizon).
    double pdf(Vec3 l) const;

    // Maps a point of [0,1)^2 to a reflected direction distributed by pdf() [H18, listing 1].
    // `h_out`, when not null, receives the sampled microfacet normal.
    Vec3 sample(double u1, double u2, Vec3* h_out = nullptr) const;

    // eval(l) / pdf(l) = G2(v, l) / G1(v), in [0, 1]: the estimator weight of sample().
    double weight(Vec3 l) const;

    // eval() and pdf() from D(h) already computed for h = normalize(v + l) (the lobe error's
    // inner loop evaluates both at the same point). eval_from_d requires l.z > 0.
    double pdf_from_d(double d) const { return g1_v_ * d / (4.0 * v_.z); }
    double eval_from_d(double d, Vec3 l) const { return d / ((1.0 + lambda_v_ + ggx_lambda(alpha_, l)) * 4.0 * v_.z); }

  private:
    double alpha_;
    Vec3 v_;
    double lambda_v_;
    double g1_v_;
};

}  // namespace verve::ltc_fit
