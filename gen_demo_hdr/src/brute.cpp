// The Brute prefilter method: the split-sum integral as a sum over every texel of a source mip,
// with a near/far split for the sharp levels (see prefilter.h).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "brute.h"
#include "kernel_sums.h"
#include "verve/gen_demo_hdr/ggx.h"

namespace verve::ibl {

using namespace detail;

namespace {

// The brute-force table of one source mip of size s. With clusters (ratio r > 1), the entries
// are ordered cluster by cluster: the r x r texels under texel c of the mip of size s / r are
// fine[c r^2, (c + 1) r^2), and `coarse` holds each cluster as one entry (its luminance and
// geometric centroids, its radiance x solid angle and solid angle: the sums of its texels').
struct BruteTable {
    KernelTable fine, coarse;
    std::uint32_t ratio = 1;
    std::size_t cluster_texels = 0;  // r^2
};

void resize_table(KernelTable& t, std::size_t count) {
    t.count = count;
    const std::size_t padded = (count + kLanes - 1) / kLanes * kLanes;
    for (auto* v : {&t.dx, &t.dy, &t.dz, &t.lr, &t.lg, &t.lb, &t.gx, &t.gy, &t.gz, &t.w}) v->assign(padded, 0.0f);
}

void set_entry(KernelTable& t, std::size_t at, const Vec3& d, const Vec3& g, const double rgb_omega[3], double omega) {
    t.dx[at] = d[0], t.dy[at] = d[1], t.dz[at] = d[2];
    t.gx[at] = g[0], t.gy[at] = g[1], t.gz[at] = g[2];
    t.lr[at] = float(rgb_omega[0]), t.lg[at] = float(rgb_omega[1]), t.lb[at] = float(rgb_omega[2]);
    t.w[at] = float(omega);
}

BruteTable make_table(const PrefilterSource& source, std::uint32_t size, std::uint32_t ratio) {
    const CubeMap& m = source.mip(size);
    const std::vector<Vec3> dirs = source.centroids(size);
    const std::vector<Vec3> geo = source.geometric_centroids(size);
    const std::vector<float> omega = face_solid_angles(size);
    BruteTable t;
    t.ratio = ratio;
    t.cluster_texels = std::size_t(ratio) * ratio;
    resize_table(t.fine, m.texel_count());
    const std::uint32_t c = size / ratio;
    std::vector<Vec3> cdirs, cgeo;
    if (ratio > 1) {
        resize_table(t.coarse, std::size_t(kFaces) * c * c);
        cdirs = source.centroids(c);
        cgeo = source.geometric_centroids(c);
    }
    std::size_t at = 0;
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t cy = 0; cy < c; ++cy)
            for (std::uint32_t cx = 0; cx < c; ++cx) {
                double sum[3] = {0, 0, 0}, sum_omega = 0;
                for (std::uint32_t j = 0; j < ratio; ++j)
                    for (std::uint32_t i = 0; i < ratio; ++i) {
                        const std::uint32_t x = cx * ratio + i, y = cy * ratio + j;
                        const std::size_t texel = (std::size_t(f) * size + y) * size + x;
                        const double o = omega[std::size_t(y) * size + x];
                        const double lo[3] = {m.rgb[texel * 3] * o, m.rgb[texel * 3 + 1] * o, m.rgb[texel * 3 + 2] * o};
                        set_entry(t.fine, at++, dirs[texel], geo[texel], lo, o);
                        for (int k = 0; k < 3; ++k) sum[k] += lo[k];
                        sum_omega += o;
                    }
                if (ratio > 1) {
                    const std::size_t ci = (std::size_t(f) * c + cy) * c + cx;
                    set_entry(t.coarse, ci, cdirs[ci], cgeo[ci], sum, sum_omega);
                }
            }
    return t;
}

// The far part: the clusters whose geometric centroid is farther from n than the near radius
// (cos < cos_near), each as one entry, added to `acc`; the indices of the others (near) are
// appended to `near` in order.
void add_far_lanes(const KernelTable& t, const KernelLanes& kernel, float cos_near, LaneSums& acc,
                   std::vector<std::uint32_t>& near) {
    const F4 limit = splat(cos_near);
    for (std::size_t j = 0; j < t.dx.size(); j += kLanes)
        for (std::size_t h = 0; h < 2; ++h) {
            const std::size_t o = j + 4 * h;
            const F4 c = kernel.nx * load4(&t.gx[o]) + kernel.ny * load4(&t.gy[o]) + kernel.nz * load4(&t.gz[o]);
            const I4 far = c <= limit;
            const F4 k = std::bit_cast<F4>(std::bit_cast<I4>(kernel(&t.dx[o], &t.dy[o], &t.dz[o])) & far);
            const F4 w = std::bit_cast<F4>(std::bit_cast<I4>(load4(&t.w[o])) & far);
            acc.r[h] += k * load4(&t.lr[o]);
            acc.g[h] += k * load4(&t.lg[o]);
            acc.b[h] += k * load4(&t.lb[o]);
            acc.w[h] += kernel(&t.gx[o], &t.gy[o], &t.gz[o]) * w;
            if (((c > limit)[0] | (c > limit)[1] | (c > limit)[2] | (c > limit)[3]) != 0)
                for (std::size_t l = 0; l < 4; ++l)
                    if (!far[l] && o + l < t.count) near.push_back(std::uint32_t(o + l));
        }
}

// The level's value in direction n. The numerator places each texel's energy at its luminance
// centroid (exact first moment of a sub-texel sun); the normaliser sum_j K(n.g_j) Omega_j uses
// the geometric centroids g_j, a quadrature of int K that does not depend on the image. With the
// luminance centroids in both, a large bright region with sharp edges biased the normaliser and
// the rough levels lost up to 3% of their energy (WideFloatRange.exr); for a uniform texel the two
// coincide, so a constant environment stays exactly constant (also with clusters: a cluster's
// two centroids then coincide too). Float lanes: at most a few thousand entries per output (the
// far clusters, then the near texels, each in a fixed order), then double.
Vec3 brute_one(const BruteTable& t, const Vec3& n, float alpha2, float cos_near, std::vector<std::uint32_t>& near) {
    std::array<double, 4> sums{};  // r, g, b, w
    const KernelLanes kernel(n, alpha2);
    if (t.ratio == 1) {
        add_kernel_sums<true>(t.fine, kernel, 0, t.fine.dx.size(), sums);
    } else {
        near.clear();
        LaneSums acc;
        add_far_lanes(t.coarse, kernel, cos_near, acc, near);
        acc.flush(sums);
        for (const std::uint32_t c : near)
            add_kernel_lanes<true>(t.fine, kernel, c * t.cluster_texels, (c + 1) * t.cluster_texels, acc);
        acc.flush(sums);
    }
    const auto [r, g, b, w] = sums;
    if (!(w > 0)) return {0, 0, 0};
    return {float(r / w), float(g / w), float(b / w)};
}

}  // namespace

namespace {

// The level at the texel centres of an n x n face.
CubeMap brute_at(const BruteTable& table, std::uint32_t n, float alpha2, float cos_near) {
    CubeMap out(n, kUninitialised);  // every texel written below
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(6) * n * n, 8), [&](const auto& range) {
        std::vector<std::uint32_t> near_clusters;
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const int f = int(i / (std::size_t(n) * n));
            const auto y = std::uint32_t((i / n) % n);
            const auto x = std::uint32_t(i % n);
            const Vec3 v = brute_one(table, texel_direction(f, n, x, y), alpha2, cos_near, near_clusters);
            for (int c = 0; c < 3; ++c) out.rgb[i * 3 + std::size_t(c)] = v[std::size_t(c)];
        }
    });
    return out;
}

}  // namespace

CubeMap brute_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality) {
    // Clusters of 4 x 4 or 8 x 8 texels: whole multiples of the kLanes float lanes.
    const std::uint32_t ratio =
        plan.brute_source >= quality.cluster_min_source ? std::clamp(quality.cluster_ratio, 4u, 8u) & ~3u : 1u;
    const BruteTable table = make_table(source, plan.brute_source, ratio);
    const float alpha = alpha_from_roughness(plan.roughness);
    const float alpha2 = alpha * alpha;
    // Near radius: the lobe's core (near_fwhm widths), and never closer than near_clusters cluster
    // radii (a cluster's half diagonal at a face centre, atan(sqrt 2 r / s)), where a cluster
    // summed as one entry would misplace the kernel's curvature.
    const double cluster_radius = std::atan(std::sqrt(2.0) * ratio / plan.brute_source);
    const double near = std::max(quality.near_fwhm * lobe_fwhm(plan.roughness), quality.near_clusters * cluster_radius);
    const float cos_near = near >= std::numbers::pi ? -2.0f : float(std::cos(near));
    if (quality.half_resolution_above == 0 || plan.size <= quality.half_resolution_above)
        return brute_at(table, plan.size, alpha2, cos_near);
    // Half the resolution, read back with the seamless bilinear sampler at the level's texel centres.
    const CubeSampler half(std::vector<CubeMap>{brute_at(table, plan.size / 2, alpha2, cos_near)});
    const std::uint32_t n = plan.size;
    CubeMap out(n, kUninitialised);  // every texel written below
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(6) * n * n, 256), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const int f = int(i / (std::size_t(n) * n));
            const Vec3 v = half.bilinear(texel_direction(f, n, std::uint32_t(i % n), std::uint32_t((i / n) % n)), 0);
            for (int c = 0; c < 3; ++c) out.rgb[i * 3 + std::size_t(c)] = v[std::size_t(c)];
        }
    });
    return out;
}

}  // namespace verve::ibl
