// Sanitising and luminance compression (see image.h).
#include "verve/gen_demo_hdr/image.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <functional>
#include <limits>

namespace verve::ibl {
namespace {

// Texels per task of the passes below: each pass is serial in the process's critical path
// (between reading the file and resampling), so both cores share it; the counts are integer sums
// and the result does not depend on the split.
constexpr std::size_t kTexelGrain = std::size_t(1) << 15;

std::size_t count_suspicious(const Image& image) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, image.rgb.size(), 3 * kTexelGrain), std::size_t(0),
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t n) {
            // A loop compilers vectorise: every channel finite and >= 0 (NaN and +-Inf fail one of
            // the two comparisons; -0 passes, as below).
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const float v = image.rgb[i];
                n += !(v >= 0.0f && v <= std::numeric_limits<float>::max());
            }
            return n;
        },
        std::plus<>());
}

}  // namespace

SanitizeCounts sanitize(Image& image) {
    SanitizeCounts counts;
    const std::size_t texels = std::size_t(image.width) * image.height;
    // The common case first: nothing to change.
    if (count_suspicious(image) == 0) return counts;
    // Texels are independent and the counts integer sums: in parallel, the same whatever the split.
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, texels, kTexelGrain), counts,
        [&](const tbb::blocked_range<std::size_t>& r, SanitizeCounts n) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                float* p = &image.rgb[i * 3];
                bool nan = false, inf = false, neg = false;
                for (int c = 0; c < 3; ++c) {
                    if (std::isnan(p[c])) {
                        nan = true;
                        p[c] = 0.0f;
                    } else if (std::isinf(p[c])) {
                        inf = true;
                        p[c] = 0.0f;
                    } else if (p[c] < 0.0f) {
                        neg = true;
                        p[c] = 0.0f;
                    }
                }
                n.nan += nan;
                n.inf += inf;
                n.negative += neg;
            }
            return n;
        },
        [](SanitizeCounts a, const SanitizeCounts& b) {
            a.nan += b.nan;
            a.inf += b.inf;
            a.negative += b.negative;
            return a;
        });
}

std::uint64_t clamp_luminance(Image& image, float max_luminance) {
    const std::size_t texels = std::size_t(image.width) * image.height;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, texels, kTexelGrain), std::uint64_t(0),
        [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t count) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                float* p = &image.rgb[i * 3];
                const float y = luminance(p[0], p[1], p[2]);
                if (y > max_luminance) {
                    const float s = max_luminance / y;
                    for (int c = 0; c < 3; ++c) p[c] *= s;
                    ++count;
                }
            }
            return count;
        },
        std::plus<>());
}

}  // namespace verve::ibl
