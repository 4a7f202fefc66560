// The split-sum DFG table (see dfg.h).
#include "verve/gen_demo_hdr/dfg.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "verve/gen_demo_hdr/ggx.h"

namespace verve::ibl {

std::vector<float> compute_dfg(std::uint32_t size, std::uint32_t samples) {
    std::vector<float> out(std::size_t(size) * size * 2);
    tbb::parallel_for(0u, size, [&](std::uint32_t y) {
        const double r = (y + 0.5) / size;
        const double alpha = r * r;
        const double k = alpha / 2.0;
        for (std::uint32_t x = 0; x < size; ++x) {
            const double nv = (x + 0.5) / size;
            const double vx = std::sqrt(1.0 - nv * nv), vz = nv;
            double a = 0, b = 0;
            for (std::uint32_t i = 0; i < samples; ++i) {
                float u, v;
                hammersley(i, samples, u, v);
                const Vec3 h = sample_ggx_half(u, v, float(alpha));
                const double vh = vx * h[0] + vz * h[2];
                const double lz = 2.0 * vh * h[2] - vz;  // l = 2 (v.h) h - v
                if (lz <= 0 || vh <= 0) continue;
                const double nh = h[2];
                const double g = (nv / (nv * (1 - k) + k)) * (lz / (lz * (1 - k) + k));
                const double gvis = g * vh / (nh * nv);
                const double fc = std::pow(1.0 - vh, 5.0);
                a += (1.0 - fc) * gvis;
                b += fc * gvis;
            }
            out[(std::size_t(y) * size + x) * 2] = float(a / samples);
            out[(std::size_t(y) * size + x) * 2 + 1] = float(b / samples);
        }
    });
    return out;
}

}  // namespace verve::ibl
