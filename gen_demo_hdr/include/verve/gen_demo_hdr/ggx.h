// The GGX (Trowbridge-Reitz) distribution, its importance sampling and the prefilter kernel.
//
// References:
//   B. Walter et al., "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007, eq. 33
//     (D) and eq. 35-36 (sampling the half vector).
//   B. Karis, "Real Shading in Unreal Engine 4", SIGGRAPH 2013 course notes: perceptual roughness
//     r with alpha = r^2; the split-sum prefilter with n = v = r, weighting samples by n.l.
//   T. Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017 (tangent frame).
#pragma once

#include <cstdint>
#include <vector>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl {

// alpha = r^2 (Karis 2013, after Burley 2012), for perceptual roughness r in [0, 1].
inline float alpha_from_roughness(float r) {
    return r * r;
}

// D(h) = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2) (Walter et al. eq. 33), cos_h = n.h.
double ggx_d(double cos_h, double alpha);

// The split-sum prefilter kernel as a function of c = n.l, up to a constant factor:
//   K(c) = D(h) max(c, 0) with n = v, so n.h = sqrt((1 + c) / 2).
// Karis' estimator sum L(l_k) (n.l_k) / sum (n.l_k) over samples of pdf D(h)(n.h) / (4 v.h)
// converges to  int L(l) K(n.l) dl / int K(n.l) dl,  which is what the brute-force paths
// integrate. The constant alpha^2 / pi cancels in the normalisation and is dropped.
inline float prefilter_kernel(float c, float alpha2) {
    if (c <= 0.0f) return 0.0f;
    const float x = 0.5f * (1.0f + c);
    const float den = x * (alpha2 - 1.0f) + 1.0f;
    return c / (den * den);
}

// The full width at half maximum of the kernel in l, 4 atan(alpha sqrt(sqrt 2 - 1)) radians
// (K falls to half its peak where tan(theta_h) = alpha sqrt(sqrt 2 - 1), theta_l = 2 theta_h).
double lobe_fwhm(float roughness);

// Z = int over the sphere of prefilter_kernel(n.l) dl, in closed form: with x = (n.h)^2 = (1 + c)/2,
// dl = 2 pi dc = 4 pi dx and A = alpha^2 - 1,
//   Z = 4 pi int_{1/2}^{1} (2x - 1) / (A x + 1)^2 dx,
//   int (2x - 1)/(A x + 1)^2 dx = (2 / A^2) ln(A x + 1) + (2 / A + 1) / (A (A x + 1))   (A != 0),
// and x^2 - x for A = 0 (alpha = 1). Evaluated in double.
double prefilter_kernel_integral(double alpha2);

// Point i of the n-point Hammersley set: (i / n, van der Corput radical inverse of i).
void hammersley(std::uint32_t i, std::uint32_t n, float& u, float& v);

// A half vector of GGX with parameter alpha in the frame where n = +Z, from uniform (u, v):
// cos^2 theta = (1 - u) / (1 + (alpha^2 - 1) u), phi = 2 pi v (Walter et al. eq. 35-36).
Vec3 sample_ggx_half(float u, float v, float alpha);

// Duff et al. 2017: t, b such that (t, b, n) is a right-handed orthonormal basis.
void orthonormal_basis(const Vec3& n, Vec3& t, Vec3& b);

// One prefilter sample in the local frame (n = v = +Z): the light direction, its weight n.l and
// log2 of the solid angle the sample represents, log2(1 / (count * pdf(l))) with
// pdf(l) = D(h) (n.h) / (4 v.h) = D(h) / 4.
struct LocalSample {
    Vec3 l;
    float weight;
    float log2_solid_angle;
};

// The `count` Hammersley samples of the GGX lobe of `alpha`, those below the horizon dropped.
std::vector<LocalSample> ggx_local_samples(float alpha, std::uint32_t count);

}  // namespace verve::ibl
