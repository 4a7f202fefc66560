// The error of a prefiltered level against a brute-force reference, as --report publishes it.
//
// Measured the way a shader reads a level: at texel centres, point values. The reference texel
// is the split-sum integral (ggx.h) in the direction of the texel's centre, V = N:
//   L(n) = sum_j K(n.d_j) L_j Omega_j / sum_j K(n.d_j) Omega_j,
// a brute-force sum over every texel j of a source mip (the whole sphere, no sampling, no
// truncation of GGX's tail), d_j the texel's centre direction and Omega_j its exact solid angle,
// in float lanes per block of 1024 texels accumulated in double. It shares only the 4-lane kernel
// evaluation (kernel_sums.h) with the prefilter methods (prefilter.h): not their luminance
// centroids, clusters, half-size evaluation or sample sets. The source mip is the full source
// (at least kReferenceMinSource, so every level of a 256^2 chain sums the 512^2 source: a sun
// placed at a coarse texel's centre would be misplaced by up to half that texel), and finer than
// 1/kReferenceTexelsPerFwhm of the lobe's width (lobe_fwhm) where a larger source allows. Level 0's
// reference is the source's own solid-angle box filter of that size (what
// Copy stores), so its error is the RGBA16F quantisation alone.
//
// Texels compared: all of them up to `max_texels`; beyond, a stratified sample: the brightest
// third of the level's texels in the source mip of the same size (where a sun's lobe puts most
// of the error) with weight 1 and a fixed pseudo-random subset of the rest weighted by the
// inverse of its sampling rate, so the sums stay unbiased. The choice does not depend on the
// output, so one reference serves every method and sample count (the benchmark sweeps).
//
// Metrics, on luminance (BT.709), every texel weighted by its solid angle:
//   rel_rmse   sqrt(sum w (Y - Y_ref)^2 / sum w Y_ref^2), the relative L2 error of the level;
//   p999_stops the 99.9th percentile (by solid angle) of |log2((Y + e) / (Y_ref + e))| with
//              e = 1% of the source's mean luminance (so black areas do not count as infinite).
#pragma once

#include <cstdint>
#include <vector>

#include "verve/gen_demo_hdr/prefilter.h"

namespace verve::ibl {

struct LevelError {
    double rel_rmse = 0;
    double p999_stops = 0;
    std::uint32_t texels_compared = 0;
};

struct LevelReference {
    std::uint32_t size = 0;
    float roughness = 0;
    std::uint32_t source_size = 0;    // the mip integrated over (0 for level 0)
    std::vector<std::size_t> texels;  // compared texel indices (face-major)
    std::vector<double> weights;      // stratum weight of each (1 / sampling rate)
    std::vector<Vec3> values;         // reference RGB at each texel's centre direction
};

// The reference of a level of face size `size` for `roughness` (multi-threaded; deterministic).
LevelReference make_reference(const PrefilterSource& source, std::uint32_t size, float roughness,
                              std::uint32_t max_texels = 1024);

// `output` is the level as stored (decoded from RGBA16F). `mean_source_luminance` sets e.
LevelError compare_to_reference(const LevelReference& reference, const CubeMap& output, double mean_source_luminance);

// The source mip size the reference integrates over for `roughness`.
inline constexpr double kReferenceTexelsPerFwhm = 16;
inline constexpr std::uint32_t kReferenceMinSource = 512;
std::uint32_t reference_source_size(std::uint32_t source_size, float roughness);

// The reference integral above in each unit direction, over every texel of `source` (any cube:
// a source mip). Multi-threaded over directions; deterministic. Also what the benchmark compares
// bilinear lookups between texel centres against.
std::vector<Vec3> reference_values(const CubeMap& source, float roughness, const std::vector<Vec3>& directions);

}  // namespace verve::ibl
