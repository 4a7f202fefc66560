// A Linearly Transformed Cosine: the clamped cosine distribution Do(w) = max(0, w.z) / pi
// carried through a 3x3 matrix M [HDHN16].
//
// Reference:
//   [HDHN16] Heitz, Dupuy, Hill, Neubelt, "Real-Time Polygonal-Light Shading with Linearly
//            Transformed Cosines", SIGGRAPH 2016. Density: eq. 1-2 (section 3.1); polygon
//            integral: section 3.3 (eq. 11), with Lambert's edge formula for the cosine.
//
// For an isotropic BRDF with the view in the xz-plane the matrix has the block form the tables
// store (docs/formats/ltc.md): the inverse matrix, normalised by its middle element,
//        | m00  0  m02 |
//   M^-1=|  0   1   0  |
//        | m20  0  m22 |
// Four free entries; the scale of M^-1 cancels in the density, so fixing m11 = 1 loses nothing.
#pragma once

#include <span>

#include "verve/ltc_fit/vec3.h"

namespace verve::ltc_fit {

// The four stored entries of M^-1 / m11, named by their row and column.
struct LtcParams {
    double m00 = 1, m20 = 0, m02 = 0, m22 = 1;
};

class Ltc {
  public:
    // Precondition: det(p) = m00 m22 - m02 m20 > 0 (check with valid() first).
    explicit Ltc(const LtcParams& p);

    static double det(const LtcParams& p) { return p.m00 * p.m22 - p.m02 * p.m20; }
    static bool valid(const LtcParams& p) { return det(p) > 0; }

    const LtcParams& params() const { return p_; }

    // The density D(w) over the sphere, in 1/sr, for a unit w [HDHN16 eq. 1-2]; it integrates
    // to 1 over the sphere. Can be positive below the horizon (w.z < 0).
    double eval(Vec3 w) const;

    // Maps a point of [0,1)^2 to a direction distributed by eval(): a cosine-distributed wo
    // transformed by M. `density`, when not null, receives eval() of the result (cheaply: no
    // second matrix product).
    Vec3 sample(double u1, double u2, double* density = nullptr) const;

    // The integral of D over the spherical polygon whose vertices are `vertices` (points in the
    // shading frame, relative to the shading point; 3 to 8 of them, the polygon not containing
    // the origin, wound either way) [HDHN16 section 3.3]: the vertices are transformed by M^-1,
    // clipped to the upper hemisphere and integrated with the edge formula. In [0, 1].
    double polygon_integral(std::span<const Vec3> vertices) const;

    // M^-1 w and M w for the block matrix.
    Vec3 apply_inverse(Vec3 w) const;
    Vec3 apply(Vec3 w) const;

  private:
    LtcParams p_;
    double det_inv_;        // det(M^-1)
    double a_, b_, c_, d_;  // the xz block of M = (M^-1)^-1: [[a, b], [c, d]]
};

// The cosine-weighted integral (1/pi) of max(0, w.z) over a spherical polygon already clipped
// to z >= 0, by Lambert's formula: (1/2pi) sum over edges of angle(a, b) * normalize(a x b).z.
// Unsigned. Vertices need not be unit length. At most 9 vertices.
double clipped_cosine_polygon_integral(std::span<const Vec3> vertices);

}  // namespace verve::ltc_fit
