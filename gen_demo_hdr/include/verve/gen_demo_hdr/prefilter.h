// The GGX prefilter of the specular mip chain: which method each level uses, and the methods.
//
// The chain runs from face_size down to min_face_size (chain_levels; 16 by default, chosen by
// measurement: docs/ibl.md), not to 1 x 1: a cosine-wide lobe cannot be represented by bilinear
// lookups into 2 x 2 or 1 x 1 faces, whatever they store. Level i of L levels is filtered for
// perceptual roughness r_i = i / (L - 1) (venv RoughnessMapping::Linear: the shader samples
// lod = r (L - 1)) and has face size face_size >> i. Each level holds
//   L_i(n) = int L(l) K_i(n.l) dl / int K_i(n.l) dl,   K_i(c) = D_GGX(h; alpha = r_i^2) max(c, 0)
// (Karis 2013's first split-sum term with n = v = r; see ggx.h), and a texel holds L_i in the
// direction of its centre (venv LevelTexels::CentreValue): what a shader reads there. Methods:
//   Copy        level 0 (r = 0, the mirror): the source mip of that size, box filtered by solid
//               angle.
//   Brute       the integral as a sum over every texel of the source mip of size `brute_source`
//               (the whole sphere, no truncation of GGX's long tail): the smallest mip whose
//               face-centre texel is at most 1 / brute_texels_per_fwhm of the lobe's width
//               (lobe_fwhm). Each source texel is placed at its luminance-weighted centroid
//               direction (computed from the full-resolution source), which makes the sum exact
//               for the first moment of a sub-texel sun; the normaliser sum K Omega uses the
//               geometric centroids. Near/far split for the sharp levels (a source of
//               cluster_min_source or more): the source is grouped into clusters of
//               cluster_ratio^2 texels; a cluster whose centre is farther from n than the near
//               radius (near_fwhm lobe widths, and at least near_clusters cluster radii) enters
//               the sum as one entry at its own luminance centroid with its summed radiance (a
//               Barnes-Hut style approximation of the tail: its first moment is exact and the
//               kernel's curvature across it is small there), the others texel by texel. That
//               turns level 1 of a 256^2 chain (98k texels, a 64^2 source) from 98k x 24576
//               kernel evaluations into 98k x ~2000.
//   Importance  filtered importance sampling (Colbert & Krivanek, "GPU-Based Importance Sampling",
//               GPU Gems 3 ch. 20, 2007, eq. 20-1 and 20-2) for levels whose Brute source would
//               exceed brute_max_source (large outputs, e.g. level 1 of a 1024^2 chain):
//               `samples` Hammersley GGX samples at the texel's centre direction, each read from
//               the source mip chain at
//                 lod = max(0, 1/2 log2(Omega_s / Omega_p) + lod_bias),
//               Omega_s = 1 / (N pdf(l)) the sample's solid angle, Omega_p the base texel's exact
//               solid angle in direction l, with trilinear, seamless lookups. Bright texels are
//               split off first (a control-variate style splitting that removes the firefly
//               source instead of blurring it): every texel of luminance Y > T is clipped to T
//               (chromaticity kept) in the mips the samples read, and the clipped-off excess is
//               added exactly, as a sum over those texels at their positions, K(n.l_j) dE_j / Z
//               with Z = int K (closed form, ggx.h). T = max(16 x the mean luminance, the
//               luminance of the split_max-th brightest texel).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl {

enum class Method { Copy, Importance, Brute };
std::string_view method_name(Method m);  // "copy", "importance", "brute"

struct LevelPlan {
    std::uint32_t size = 0;
    float roughness = 0;
    Method method = Method::Copy;
    std::uint32_t samples = 0;       // Importance: samples per texel
    std::uint32_t brute_source = 0;  // Brute: face size of the source mip summed over
};

// Cost/accuracy policy. The defaults are the full quality; `fast_quality()` the fast IBL build.
// docs/ibl.md has the error against time of both.
struct Quality {
    // Brute.
    std::uint32_t brute_min_source = 16;      // the smallest source mip summed over
    float brute_texels_per_fwhm = 4;          // ... and fine enough to resolve the lobe this well
    std::uint32_t brute_max_source = 128;     // Importance instead where that source would be larger
    std::uint32_t cluster_min_source = 64;    // near/far split from this source size on
    std::uint32_t cluster_ratio = 8;          // ... clusters of ratio^2 source texels (4 or 8)
    float near_fwhm = 2;                      // near radius: this many lobe widths (lobe_fwhm) ...
    float near_clusters = 3;                  // ... and at least this many cluster radii
    std::uint32_t half_resolution_above = 0;  // > 0: levels larger are evaluated at half size and
                                              // read back bilinearly (fast)
    // Importance.
    std::uint32_t level1_samples = 128;  // samples of the first Importance level
    float growth = 1.5f;                 // each further level multiplies the count by this
    std::uint32_t max_samples = 512;
    float lod_bias = 0.5f;           // added to the filtered-importance-sampling lod
    std::uint32_t split_max = 1024;  // at most this many bright texels are split off
    float resample_density = 1.5f;   // equirect -> cube lookups per input texel (projection.h)
};
Quality full_quality();
Quality fast_quality();

// The smallest face size of a chain unless asked otherwise (gen_demo_hdr --min-size).
inline constexpr std::uint32_t kDefaultMinFaceSize = 16;

// Levels of a chain from face_size (a power of two) halving down to min_face_size, two at least
// when face_size > 1 (the mirror and roughness 1), one for a 1 x 1 face.
std::uint32_t chain_levels(std::uint32_t face_size, std::uint32_t min_face_size);

// The source face size Brute sums over for `roughness`: brute_min_source, doubled until a
// face-centre texel (2 / src radians) is at most 1 / brute_texels_per_fwhm of lobe_fwhm, at most
// `source_size`.
std::uint32_t brute_source_for(float roughness, std::uint32_t source_size, const Quality& q);

// The plan of every level for an output of `face_size` down to `min_face_size` (powers of two)
// from a source cube of `source_size` (a power of two >= face_size).
std::vector<LevelPlan> plan_levels(std::uint32_t face_size, std::uint32_t min_face_size, std::uint32_t source_size,
                                   const Quality& q);

// Everything the methods read, built once from the full-resolution source cube.
class PrefilterSource {
  public:
    // `split_max`: at most this many bright texels are split off (see Importance above).
    // Without `for_importance` (a plan with no Importance level) there is no sampler and nothing
    // is split off: sampler() must not be used.
    // `centroid_max`: the centroids of the mips from 4^2 up to this size (at most 128^2) are cached
    // at construction (a plan's largest Brute source: a 256^2 chain needs 64^2, 32^2 in fast);
    // other sizes are computed when asked, from the full-resolution source.
    explicit PrefilterSource(CubeMap source, std::uint32_t split_max = 1024, bool for_importance = true,
                             std::uint32_t centroid_max = 128);

    const std::vector<CubeMap>& mips() const { return mips_; }
    // Seamless sampler over the clipped mips (bright texels at most `split_threshold()`).
    const CubeSampler& sampler() const { return sampler_; }
    float split_threshold() const { return threshold_; }
    // The split-off excess: direction and radiance times solid angle of each bright texel.
    const std::vector<Vec3>& split_directions() const { return split_dirs_; }
    const std::vector<Vec3>& split_energy() const { return split_energy_; }
    // The mip of face size `size` (a power of two <= the source size).
    const CubeMap& mip(std::uint32_t size) const;
    // Per texel of the mip of face size `size`: the luminance-weighted centroid direction of the
    // source texels it covers (the geometric centroid where they are all black).
    std::vector<Vec3> centroids(std::uint32_t size) const;
    // The solid-angle-weighted (geometric) centroid directions of the same texels.
    std::vector<Vec3> geometric_centroids(std::uint32_t size) const;

  private:
    // Per texel of a mip: the luminance-weighted and the solid-angle-weighted sums of the source
    // texel directions it covers (their normalised sums are the centroids).
    struct CentroidSums {
        std::uint32_t size = 0;
        std::vector<double> lum, geo;  // 6 * size^2 * 3
        CentroidSums halved() const;   // the sums of the mip half the size (2 x 2 children)
        std::vector<Vec3> directions(bool geometric) const;
    };
    CentroidSums centroid_sums(std::uint32_t size) const;

    std::vector<CubeMap> mips_;
    std::vector<std::uint32_t> centroid_sizes_;  // cached at construction: 4 .. centroid_max
    std::vector<std::vector<Vec3>> centroid_cache_, geometric_cache_;
    float threshold_ = 0;
    std::vector<Vec3> split_dirs_, split_energy_;
    CubeSampler sampler_;
};

// Filters one level as planned. Multi-threaded through TBB (in the caller's task arena); the
// result does not depend on the number of threads: every texel is computed by one task, in a
// fixed order.
CubeMap prefilter_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality);

}  // namespace verve::ibl
