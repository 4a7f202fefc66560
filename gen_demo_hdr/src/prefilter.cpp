// GGX prefilter methods: copy, filtered importance sampling, brute force (see prefilter.h).
#include "verve/gen_demo_hdr/prefilter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>

#include "brute.h"
#include "kernel_sums.h"
#include "verve/gen_demo_hdr/ggx.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

std::string_view method_name(Method m) {
    switch (m) {
        case Method::Copy: return "copy";
        case Method::Importance: return "importance";
        case Method::Brute: return "brute";
    }
    return "unknown";
}

Quality full_quality() {
    return Quality{};
}

// Measured in docs/ibl.md (error against time): the same Brute method at half the source
// resolution per lobe width, a smaller near radius, and the levels above 32^2 evaluated at half
// resolution and read back bilinearly. The source cube and level 0 are full's (a coarser resample
// misses up to half of a small sun's energy in level 0).
Quality fast_quality() {
    Quality q;
    q.brute_min_source = 8;
    q.brute_texels_per_fwhm = 2;
    q.cluster_min_source = 32;
    q.cluster_ratio = 4;
    q.near_clusters = 2.5f;
    q.half_resolution_above = 32;
    q.level1_samples = 16;
    q.max_samples = 64;
    q.split_max = 128;
    return q;
}

std::uint32_t brute_source_for(float roughness, std::uint32_t source_size, const Quality& q) {
    const double fwhm = lobe_fwhm(roughness);
    std::uint32_t src = std::min(source_size, std::max(q.brute_min_source, 1u));
    // A face-centre texel spans 2 / src radians.
    while (src < source_size && 2.0 / src > fwhm / q.brute_texels_per_fwhm) src *= 2;
    return src;
}

std::uint32_t chain_levels(std::uint32_t face_size, std::uint32_t min_face_size) {
    std::uint32_t levels = 1;
    while ((face_size >> (levels - 1)) > std::max(1u, min_face_size)) ++levels;
    // A chain needs its roughness-1 level: two levels at least (16 -> 8 for --size 16).
    if (levels == 1 && face_size > 1) levels = 2;
    return levels;
}

std::vector<LevelPlan> plan_levels(std::uint32_t face_size, std::uint32_t min_face_size, std::uint32_t source_size,
                                   const Quality& q) {
    const std::uint32_t levels = chain_levels(face_size, min_face_size);
    std::vector<LevelPlan> plan;
    double samples = q.level1_samples;
    for (std::uint32_t i = 0; i < levels; ++i) {
        LevelPlan p;
        p.size = std::max(1u, face_size >> i);
        p.roughness = levels == 1 ? 0.0f : float(i) / float(levels - 1);
        const std::uint32_t brute = brute_source_for(p.roughness, source_size, q);
        if (i == 0) {
            p.method = Method::Copy;
        } else if (brute <= q.brute_max_source) {
            p.method = Method::Brute;
            p.brute_source = brute;
        } else {
            p.method = Method::Importance;
            p.samples = std::min(q.max_samples, std::uint32_t(std::lround(samples)));
            samples *= q.growth;
        }
        plan.push_back(p);
    }
    return plan;
}

namespace {

constexpr double kSplitOverMean = 16.0;

}  // namespace

PrefilterSource::PrefilterSource(CubeMap source, std::uint32_t split_max, bool for_importance,
                                 std::uint32_t centroid_max)
    : mips_(build_mip_chain(std::move(source))) {
    const std::size_t kMaxSplit = split_max;
    const CubeMap& base = mips_.front();
    const std::uint32_t n = base.size;
    const std::vector<float> omega = face_solid_angles(n);
    // The luminance- and solid-angle-weighted direction sums at 128^2 (or the source size) in one
    // pass over the source, then summed 2 x 2 for each smaller size down to 4^2 (Brute's tables).
    std::uint32_t top = 4;
    while (top * 2 <= std::min(128u, centroid_max) && top * 2 <= n) top *= 2;
    if (top <= n) {
        CentroidSums sums = centroid_sums(top);
        for (;;) {
            centroid_sizes_.insert(centroid_sizes_.begin(), sums.size);
            centroid_cache_.insert(centroid_cache_.begin(), sums.directions(false));
            geometric_cache_.insert(geometric_cache_.begin(), sums.directions(true));
            if (sums.size <= 4) break;
            sums = sums.halved();
        }
    }
    if (!for_importance) return;  // no sampler, nothing split off
    const auto e = cube_integral(base);
    const double mean = (0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]) / (4.0 * std::numbers::pi);
    std::vector<float> lum(base.texel_count());
    for (std::size_t i = 0; i < lum.size(); ++i)
        lum[i] = luminance(base.rgb[i * 3], base.rgb[i * 3 + 1], base.rgb[i * 3 + 2]);
    double t = kSplitOverMean * mean;
    if (lum.size() > kMaxSplit) {
        // T = max(16 mean, the (split_max + 1)-th largest luminance): only texels above 16 mean
        // can raise it, so the selection runs over those (usually a few thousand, not all).
        std::vector<float> candidates;
        for (const float y : lum)
            if (double(y) > t) candidates.push_back(y);
        if (candidates.size() > kMaxSplit) {
            std::nth_element(candidates.begin(), candidates.begin() + std::ptrdiff_t(kMaxSplit), candidates.end(),
                             std::greater<float>());
            t = std::max(t, double(candidates[kMaxSplit]));
        }
    }
    threshold_ = float(t);
    CubeMap clipped = base;
    bool any = false;
    for (std::size_t i = 0; i < lum.size() && t > 0; ++i) {
        if (!(lum[i] > threshold_)) continue;
        const float keep = threshold_ / lum[i];
        const int f = int(i / (std::size_t(n) * n));
        const auto y = std::uint32_t((i / n) % n), x = std::uint32_t(i % n);
        const float o = omega[i % (std::size_t(n) * n)];
        Vec3 excess;
        for (int c = 0; c < 3; ++c) {
            const float v = base.rgb[i * 3 + std::size_t(c)];
            clipped.rgb[i * 3 + std::size_t(c)] = v * keep;
            excess[std::size_t(c)] = (v - v * keep) * o;
        }
        split_dirs_.push_back(texel_direction(f, n, x, y));
        split_energy_.push_back(excess);
        any = true;
    }
    sampler_ = any ? CubeSampler(build_mip_chain(std::move(clipped))) : CubeSampler(mips_);
}

const CubeMap& PrefilterSource::mip(std::uint32_t size) const {
    for (const CubeMap& m : mips_)
        if (m.size == size) return m;
    assert(false && "no mip of that size");
    return mips_.back();
}

std::vector<Vec3> PrefilterSource::centroids(std::uint32_t size) const {
    for (std::size_t i = 0; i < centroid_sizes_.size(); ++i)
        if (centroid_sizes_[i] == size) return centroid_cache_[i];
    return centroid_sums(size).directions(false);
}

std::vector<Vec3> PrefilterSource::geometric_centroids(std::uint32_t size) const {
    for (std::size_t i = 0; i < centroid_sizes_.size(); ++i)
        if (centroid_sizes_[i] == size) return geometric_cache_[i];
    return centroid_sums(size).directions(true);
}

PrefilterSource::CentroidSums PrefilterSource::centroid_sums(std::uint32_t size) const {
    const CubeMap& base = mips_.front();
    const std::uint32_t n = base.size;
    const std::uint32_t ratio = n / size;
    CentroidSums out;
    out.size = size;
    out.lum.assign(std::size_t(6) * size * size * 3, 0.0);
    out.geo.assign(out.lum.size(), 0.0);
    const std::vector<float> omega = face_solid_angles(n);
    // One task per face: a face's source texels only add to that face's cells, in a fixed order.
    // A row's `ratio` consecutive texels of one cell add into registers (the same additions in the
    // same order as into the cell's memory: no store-to-load chain per texel, no divisions).
    tbb::parallel_for(0, kFaces, [&](int f) {
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t cx = 0; cx < size; ++cx) {
                const std::size_t t = ((std::size_t(f) * size + y / ratio) * size + cx) * 3;
                double lum[3] = {out.lum[t], out.lum[t + 1], out.lum[t + 2]};
                double geo[3] = {out.geo[t], out.geo[t + 1], out.geo[t + 2]};
                for (std::uint32_t x = cx * ratio; x != (cx + 1) * ratio; ++x) {
                    const Vec3 d = texel_direction(f, n, x, y);
                    const float* p = &base.rgb[base.texel_index(f, x, y)];
                    const double o = omega[std::size_t(y) * n + x];
                    const double wy = double(luminance(p[0], p[1], p[2])) * o;
                    for (std::size_t c = 0; c < 3; ++c) {
                        lum[c] += wy * d[c];
                        geo[c] += o * d[c];
                    }
                }
                for (std::size_t c = 0; c < 3; ++c) {
                    out.lum[t + c] = lum[c];
                    out.geo[t + c] = geo[c];
                }
            }
    });
    return out;
}

PrefilterSource::CentroidSums PrefilterSource::CentroidSums::halved() const {
    CentroidSums out;
    out.size = size / 2;
    out.lum.assign(std::size_t(6) * out.size * out.size * 3, 0.0);
    out.geo.assign(out.lum.size(), 0.0);
    // Faces in parallel: each adds only into its own cells, in the same order as one thread.
    tbb::parallel_for(0, kFaces, [&](int f) {
        for (std::uint32_t y = 0; y < size; ++y)
            for (std::uint32_t x = 0; x < size; ++x) {
                const std::size_t s = ((std::size_t(f) * size + y) * size + x) * 3;
                const std::size_t t = ((std::size_t(f) * out.size + y / 2) * out.size + x / 2) * 3;
                for (int c = 0; c < 3; ++c) {
                    out.lum[t + std::size_t(c)] += lum[s + std::size_t(c)];
                    out.geo[t + std::size_t(c)] += geo[s + std::size_t(c)];
                }
            }
    });
    return out;
}

std::vector<Vec3> PrefilterSource::CentroidSums::directions(bool geometric) const {
    std::vector<Vec3> out(std::size_t(6) * size * size);
    // Cells are independent: in parallel (serial on the main thread before, for every size).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const double* m = geometric ? &geo[i * 3] : &lum[i * 3];
            double len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
            if (!(len > 1e-30)) {
                m = &geo[i * 3];
                len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
            }
            out[i] = {float(m[0] / len), float(m[1] / len), float(m[2] / len)};
        }
    });
    return out;
}

namespace {

using namespace detail;

// The split-off texels as a table (gx, gy, gz and w unused).
KernelTable make_split_table(const PrefilterSource& source) {
    KernelTable t;
    const auto& d = source.split_directions();
    const auto& e = source.split_energy();
    t.count = d.size();
    const std::size_t padded = (d.size() + kLanes - 1) / kLanes * kLanes;
    for (auto* v : {&t.dx, &t.dy, &t.dz, &t.lr, &t.lg, &t.lb}) v->assign(padded, 0.0f);
    for (std::size_t i = 0; i < d.size(); ++i) {
        t.dx[i] = d[i][0], t.dy[i] = d[i][1], t.dz[i] = d[i][2];
        t.lr[i] = e[i][0], t.lg[i] = e[i][1], t.lb[i] = e[i][2];
    }
    return t;
}

// sum_j K(n.d_j) E_j (unnormalised), in kLanes float lanes, then double, lane 0 first.
Vec3 kernel_sums(const KernelTable& t, const Vec3& n, float alpha2) {
    std::array<double, 4> sums{};
    add_kernel_sums<false>(t, KernelLanes(n, alpha2), 0, t.dx.size(), sums);
    return {float(sums[0]), float(sums[1]), float(sums[2])};
}

}  // namespace

namespace {

CubeMap copy_level(const PrefilterSource& source, std::uint32_t size) {
    return source.mip(size);
}

CubeMap importance_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality) {
    const float lod_bias = quality.lod_bias;
    const float alpha = alpha_from_roughness(plan.roughness);
    const std::vector<LocalSample> samples = ggx_local_samples(alpha, plan.samples);
    const CubeSampler& sampler = source.sampler();
    const KernelTable split = make_split_table(source);
    const float alpha2 = alpha * alpha;
    const double z = prefilter_kernel_integral(double(alpha2));
    // log2 of the base texel's solid angle in unit direction l: (2 / n0)^2 |ma|^3, since the
    // area element of a face is dA / (1 + a^2 + b^2)^(3/2) and 1 + a^2 + b^2 = 1 / ma^2.
    const float log2_texel = 2.0f * std::log2(2.0f / float(sampler.base_size()));
    CubeMap out(plan.size, kUninitialised);  // every texel written below
    const std::uint32_t n = plan.size;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(6) * n), [&](const auto& range) {
        for (std::size_t row = range.begin(); row != range.end(); ++row) {
            const int f = int(row / n);
            const auto y = std::uint32_t(row % n);
            for (std::uint32_t x = 0; x < n; ++x) {
                // The value at the texel's centre direction (what a shader reads there).
                const Vec3 nd = texel_direction(f, n, x, y);
                Vec3 t, b;
                orthonormal_basis(nd, t, b);
                double acc[3] = {0, 0, 0};
                double wsum = 0;
                for (const LocalSample& s : samples) {
                    const Vec3 l = {t[0] * s.l[0] + b[0] * s.l[1] + nd[0] * s.l[2],
                                    t[1] * s.l[0] + b[1] * s.l[1] + nd[1] * s.l[2],
                                    t[2] * s.l[0] + b[2] * s.l[1] + nd[2] * s.l[2]};
                    const float ma = std::max({std::fabs(l[0]), std::fabs(l[1]), std::fabs(l[2])});
                    const float log2_omega_p = log2_texel + 3.0f * std::log2(ma);
                    const float lod = std::max(0.0f, 0.5f * (s.log2_solid_angle - log2_omega_p) + lod_bias);
                    const Vec3 v = sampler.trilinear(l, lod);
                    for (int c = 0; c < 3; ++c) acc[c] += double(v[std::size_t(c)]) * s.weight;
                    wsum += s.weight;
                }
                float* q = &out.rgb[out.texel_index(f, x, y)];
                for (int c = 0; c < 3; ++c) q[c] = wsum > 0 ? float(acc[c] / wsum) : 0.0f;
                if (split.count > 0) {
                    // The split-off bright texels, exactly.
                    const Vec3 sums = kernel_sums(split, nd, alpha2);
                    for (int c = 0; c < 3; ++c) q[c] += float(sums[std::size_t(c)] / z);
                }
            }
        }
    });
    return out;
}

}  // namespace

CubeMap prefilter_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality) {
    switch (plan.method) {
        case Method::Copy: return copy_level(source, plan.size);
        case Method::Brute: return brute_level(source, plan, quality);
        case Method::Importance: return importance_level(source, plan, quality);
    }
    return {};
}

}  // namespace verve::ibl
