// The error of a prefiltered level against a brute-force reference, as --report publishes it.
//
// The reference texel is the footprint mean (like the output, see prefilter.h) of the exact
// split-sum integral: s x s sub-positions per texel (max(3, 16 / size) per side for faces up to
// 16 texels, else 2), each a brute-force sum over the whole sphere of a source mip whose texels are at most
// 1/24 of the lobe's width (full width at half maximum in l, 4 atan(alpha sqrt(sqrt 2 - 1))), never
// coarser than 32 and the full source resolution for the narrow lobes. Level 0's reference is
// the source's own solid-angle box filter, so its error is the RGBA16F quantisation alone.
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
    std::vector<Vec3> values;         // reference RGB of each
};

// The reference of a level of face size `size` for `roughness` (multi-threaded; deterministic).
LevelReference make_reference(const PrefilterSource& source, std::uint32_t size, float roughness,
                              std::uint32_t max_texels = 1024);

// `output` is the level as stored (decoded from RGBA16F). `mean_source_luminance` sets e.
LevelError compare_to_reference(const LevelReference& reference, const CubeMap& output,
                                double mean_source_luminance);

// The source mip size the reference integrates over for `roughness`.
std::uint32_t reference_source_size(std::uint32_t source_size, float roughness);

}  // namespace verve::ibl
