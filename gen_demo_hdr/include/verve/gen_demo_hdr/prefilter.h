// The GGX prefilter of the specular mip chain: which method each level uses, and the methods.
//
// Level i of a chain of `levels` levels is filtered for perceptual roughness r_i = i / (levels - 1)
// (venv RoughnessMapping::Linear) and has face size max(1, face_size >> i). Each level holds
//   L_i(n) = int L(l) K_i(n.l) dl / int K_i(n.l) dl,   K_i(c) = D_GGX(h; alpha = r_i^2) max(c, 0)
// (Karis 2013's first split-sum term with n = v = r; see ggx.h). A texel holds the
// solid-angle-weighted mean of L_i over its footprint, like the source mips (not the value at its
// centre): this keeps every level's integral over the sphere equal to the source's, even where a
// lobe is narrower than a texel or a level has 1 x 1 faces. Three methods:
//   Copy        level 0 (r = 0, the mirror): the source mip of that size, box filtered by solid
//               angle.
//   Importance  filtered importance sampling (Colbert & Krivanek, "GPU-Based Importance Sampling",
//               GPU Gems 3 ch. 20, 2007, eq. 20-1 and 20-2): `samples` Hammersley GGX samples,
//               each read from the source mip chain at
//                 lod = max(0, 1/2 log2(Omega_s / Omega_p) + lod_bias),
//               Omega_s = 1 / (N pdf(l)) the sample's solid angle, Omega_p the base texel's exact
//               solid angle in direction l, with trilinear, seamless lookups. Sample k is taken
//               for the normal at one sub-position of a footprint_grid^2 grid over the texel
//               (4 x 4 full, 2 x 2 fast), so the footprint mean costs no extra samples.
//               Bright texels are split off first (a control-variate style splitting that
//               removes the firefly source instead of blurring it): every texel of luminance
//               Y > T is clipped to T (chromaticity kept) in the mips the samples read, and the
//               clipped-off excess is added exactly, as a sum over those texels at their
//               positions, K(n.l_j) dE_j / Z with Z = int K (closed form, ggx.h), averaged over
//               split_grid^2 sub-positions of the texel (2 x 2). T = max(16 x the mean luminance, the
//               luminance of the split_max-th brightest texel), so at most split_max (Quality) texels
//               are split off.
//   Brute       the integral as a sum over every texel of the source mip of size `brute_source`
//               (the whole sphere, no truncation of GGX's long tail). Each source texel is placed
//               at its luminance-weighted centroid direction (computed from the full-resolution
//               source), which makes the sum exact for the first moment of a sub-texel sun
//               instead of snapping it to the texel centre; the normaliser sum K Omega uses
//               the geometric centroids (see brute_one). Cheaper than sampling for the small,
//               rough levels. Faces under 32 texels are evaluated on a grid of
//               max(16, 2 size) and box filtered down to the level.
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

// Sample-count policy. The defaults are the full quality; `fast_quality()` the fast IBL build.
struct Quality {
    std::uint32_t level1_samples = 128;  // Importance samples of level 1
    float growth = 1.5f;                 // each further level multiplies the count by this
    std::uint32_t max_samples = 512;
    float lod_bias = 0.5f;                // added to the filtered-importance-sampling lod
    std::uint32_t brute_max_size = 32;    // levels with a face this small or smaller use Brute
    std::uint32_t brute_oversample = 2;   // ... summed over the source mip this many times larger
    std::uint32_t brute_min_source = 16;  // ... but at least this size
    float brute_texels_per_fwhm = 6;      // ... and fine enough to resolve the lobe this well
    std::uint32_t brute_max_source = 64;  // Importance instead where that source would be larger
    std::uint32_t split_max = 1024;       // at most this many bright texels are split off
    std::uint32_t footprint_grid = 4;     // Importance: samples spread over grid^2 sub-positions
    std::uint32_t split_grid = 2;         // Importance: split-off sum at grid^2 sub-positions
    float resample_density = 1.5f;        // equirect -> cube lookups per input texel (projection.h);
                                          // the same in both modes: the reference is built from it
};
Quality full_quality();
Quality fast_quality();

// The source face size Brute would sum over for a level: the larger of brute_min_source and
// size * brute_oversample, doubled until a face-centre texel (2 / src radians) is at most
// 1 / brute_texels_per_fwhm of the lobe's full width at half maximum (see reference.h).
std::uint32_t brute_source_for(std::uint32_t size, float roughness, const Quality& q);

// The plan of every level for an output of `face_size` (a power of two) from a source cube of
// `source_size` (a power of two >= face_size).
std::vector<LevelPlan> plan_levels(std::uint32_t face_size, std::uint32_t source_size, const Quality& q);

// Everything the methods read, built once from the full-resolution source cube.
class PrefilterSource {
  public:
    // `split_max`: at most this many bright texels are split off (see Importance above).
    explicit PrefilterSource(CubeMap source, std::uint32_t split_max = 1024);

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
    std::vector<std::uint32_t> centroid_sizes_;  // cached at construction: 16, 32, 64
    std::vector<std::vector<Vec3>> centroid_cache_, geometric_cache_;
    float threshold_ = 0;
    std::vector<Vec3> split_dirs_, split_energy_;
    CubeSampler sampler_;
};

// Filters one level as planned. Multi-threaded through TBB (in the caller's task arena); the
// result does not depend on the number of threads: every texel is computed by one task, in a
// fixed order.
CubeMap prefilter_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality);

// Brute-force prefilter in the given unit directions for `roughness`, summing over the source
// mip of face size `source_size` at its centroids (the Brute method, point-evaluated). Used by the
// reference (reference.h). Returns RGB per direction; multi-threaded, thread-count independent.
std::vector<Vec3> brute_force_directions(const PrefilterSource& source, std::uint32_t source_size,
                                         float roughness, const std::vector<Vec3>& directions);

}  // namespace verve::ibl
