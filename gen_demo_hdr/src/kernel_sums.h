// Sums of the prefilter kernel over tables of texels in float SIMD lanes, shared by the Brute
// method (brute.cpp) and the split-off bright texels of the Importance method (prefilter.cpp).
// Private to gen_demo_hdr/src.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl::detail {

inline constexpr std::size_t kLanes = 8;

// Structure-of-arrays texels, padded with zero-weight entries to a multiple of kLanes.
struct KernelTable {
    std::vector<float> dx, dy, dz, lr, lg, lb;  // luminance centroid, radiance * solid angle
    std::vector<float> gx, gy, gz, w;           // geometric centroid, solid angle (the normaliser)
    std::size_t count = 0;                      // real entries (the rest is zero padding)
};

// Four float lanes in one SIMD register (the GCC/Clang vector extension, SSE2 or NEON): each
// lane does the same IEEE operations in the same order as a scalar loop over lanes would, so the
// sums do not depend on the instruction set (GCC does not vectorise that loop by itself without
// -ffast-math).
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

inline F4 load4(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

inline F4 splat(float x) {
    return F4{x, x, x, x};
}

// prefilter_kernel (ggx.h), branch-free, in four lanes: K(c) = c / (1/2 (1 + c)(alpha^2 - 1) + 1)^2
// for c = max(0, n.d) (0 for c <= 0 or NaN: the same as std::max(0.0f, c)).
struct KernelLanes {
    F4 nx, ny, nz, am1;
    KernelLanes(const Vec3& n, float alpha2)
        : nx(splat(n[0])), ny(splat(n[1])), nz(splat(n[2])), am1(splat(alpha2 - 1.0f)) {}
    F4 operator()(const float* dx, const float* dy, const float* dz) const {
        F4 c = nx * load4(dx) + ny * load4(dy) + nz * load4(dz);
        c = std::bit_cast<F4>(std::bit_cast<I4>(c) & (c > F4{}));
        const F4 den = splat(0.5f) * (splat(1.0f) + c) * am1 + splat(1.0f);
        return c / (den * den);
    }
};

// Partial sums in kLanes float lanes: (r, g, b, w) x two registers of four.
struct LaneSums {
    F4 r[2] = {}, g[2] = {}, b[2] = {}, w[2] = {};
    // Adds the lanes to the doubles, lane 0 first (a fixed order), and clears them.
    void flush(std::array<double, 4>& sums) {
        for (std::size_t l = 0; l < kLanes; ++l) {
            sums[0] += r[l / 4][l % 4], sums[1] += g[l / 4][l % 4], sums[2] += b[l / 4][l % 4];
            sums[3] += w[l / 4][l % 4];
        }
        *this = LaneSums{};
    }
};

// Adds K(n.d_j) L_j over the texels [begin, end) of `t` (a multiple of kLanes apart) to the lanes'
// r, g, b and, with kNormaliser, K(n.g_j) Omega_j to w: each lane a fixed summation order.
template <bool kNormaliser>
void add_kernel_lanes(const KernelTable& t, const KernelLanes& kernel, std::size_t begin, std::size_t end,
                      LaneSums& acc) {
    static_assert(kLanes == 8);
    for (std::size_t j = begin; j < end; j += kLanes)
        for (std::size_t h = 0; h < 2; ++h) {
            const std::size_t o = j + 4 * h;
            const F4 k = kernel(&t.dx[o], &t.dy[o], &t.dz[o]);
            acc.r[h] += k * load4(&t.lr[o]);
            acc.g[h] += k * load4(&t.lg[o]);
            acc.b[h] += k * load4(&t.lb[o]);
            if constexpr (kNormaliser) acc.w[h] += kernel(&t.gx[o], &t.gy[o], &t.gz[o]) * load4(&t.w[o]);
        }
}

// The same over [begin, end), in float lanes per block of 512 texels, then double.
template <bool kNormaliser>
void add_kernel_sums(const KernelTable& t, const KernelLanes& kernel, std::size_t begin, std::size_t end,
                     std::array<double, 4>& sums) {
    constexpr std::size_t kBlock = 512;
    for (std::size_t start = begin; start < end; start += kBlock) {
        LaneSums acc;
        add_kernel_lanes<kNormaliser>(t, kernel, start, std::min(end, start + kBlock), acc);
        acc.flush(sums);
    }
}

}  // namespace verve::ibl::detail
