// Sanitising and luminance compression (see image.h).
#include "verve/gen_demo_hdr/image.h"

#include <cmath>
#include <limits>

namespace verve::ibl {

SanitizeCounts sanitize(Image& image) {
    SanitizeCounts counts;
    const std::size_t texels = std::size_t(image.width) * image.height;
    // The common case first, in a loop compilers vectorise: every channel finite and >= 0 (NaN
    // and +-Inf fail one of the two comparisons; -0 passes, as below).
    std::size_t suspicious = 0;
    for (const float v : image.rgb) suspicious += !(v >= 0.0f && v <= std::numeric_limits<float>::max());
    if (suspicious == 0) return counts;
    for (std::size_t i = 0; i < texels; ++i) {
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
        counts.nan += nan;
        counts.inf += inf;
        counts.negative += neg;
    }
    return counts;
}

std::uint64_t clamp_luminance(Image& image, float max_luminance) {
    std::uint64_t count = 0;
    const std::size_t texels = std::size_t(image.width) * image.height;
    for (std::size_t i = 0; i < texels; ++i) {
        float* p = &image.rgb[i * 3];
        const float y = luminance(p[0], p[1], p[2]);
        if (y > max_luminance) {
            const float s = max_luminance / y;
            for (int c = 0; c < 3; ++c) p[c] *= s;
            ++count;
        }
    }
    return count;
}

}  // namespace verve::ibl
