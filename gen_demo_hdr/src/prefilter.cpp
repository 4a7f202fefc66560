// GGX prefilter methods: copy, filtered importance sampling, brute force (see prefilter.h).
#include "verve/gen_demo_hdr/prefilter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstring>
#include <cmath>
#include <functional>
#include <numbers>

#include "verve/gen_demo_hdr/ggx.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

std::string_view method_name(Method m) {
    switch (m) {
        case Method::Copy:
            return "copy";
        case Method::Importance:
            return "importance";
        case Method::Brute:
            return "brute";
    }
    return "unknown";
}

Quality full_quality() {
    return Quality{};
}

Quality fast_quality() {
    Quality q;
    q.level1_samples = 8;  // 8, 12, 18, 27 at levels 1-4 of a 256^2 chain (docs/ibl.md: error against time)
    q.growth = 1.5f;
    q.max_samples = 64;
    q.lod_bias = 0.5f;
    q.brute_max_size = 8;
    q.brute_oversample = 1;
    q.brute_min_source = 16;
    q.split_max = 128;
    q.footprint_grid = 2;
    q.split_grid = 2;
    return q;
}

std::uint32_t brute_source_for(std::uint32_t size, float roughness, const Quality& q) {
    const double alpha = alpha_from_roughness(roughness);
    const double fwhm = 4.0 * std::atan(alpha * std::sqrt(std::sqrt(2.0) - 1.0));
    std::uint32_t src = std::max(q.brute_min_source, size * q.brute_oversample);
    // A face-centre texel spans 2 / src radians.
    while (2.0 / src > fwhm / q.brute_texels_per_fwhm) src *= 2;
    return src;
}

std::vector<LevelPlan> plan_levels(std::uint32_t face_size, std::uint32_t source_size, const Quality& q) {
    std::uint32_t levels = 1;
    while ((face_size >> (levels - 1)) > 1) ++levels;
    std::vector<LevelPlan> plan;
    double samples = q.level1_samples;
    for (std::uint32_t i = 0; i < levels; ++i) {
        LevelPlan p;
        p.size = std::max(1u, face_size >> i);
        p.roughness = levels == 1 ? 0.0f : float(i) / float(levels - 1);
        if (i == 0) {
            p.method = Method::Copy;
        } else if (p.size <= q.brute_max_size &&
                   brute_source_for(p.size, p.roughness, q) <= q.brute_max_source) {
            p.method = Method::Brute;
            p.brute_source = std::min(source_size, brute_source_for(p.size, p.roughness, q));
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

PrefilterSource::PrefilterSource(CubeMap source, std::uint32_t split_max)
    : mips_(build_mip_chain(std::move(source))) {
    const std::size_t kMaxSplit = split_max;
    const CubeMap& base = mips_.front();
    const std::uint32_t n = base.size;
    const std::vector<float> omega = face_solid_angles(n);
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
    // The luminance- and solid-angle-weighted direction sums at 64^2 (or the source size) in one
    // pass over the source, then summed 2 x 2 for each smaller size.
    std::uint32_t top = 16;
    while (top * 2 <= 64 && top * 2 <= n) top *= 2;
    if (top <= n) {
        CentroidSums sums = centroid_sums(top);
        for (;;) {
            centroid_sizes_.insert(centroid_sizes_.begin(), sums.size);
            centroid_cache_.insert(centroid_cache_.begin(), sums.directions(false));
            geometric_cache_.insert(geometric_cache_.begin(), sums.directions(true));
            if (sums.size <= 16) break;
            sums = sums.halved();
        }
    }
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
    tbb::parallel_for(0, kFaces, [&](int f) {
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const Vec3 d = texel_direction(f, n, x, y);
                const float* p = &base.rgb[base.texel_index(f, x, y)];
                const double o = omega[std::size_t(y) * n + x];
                const double wy = double(luminance(p[0], p[1], p[2])) * o;
                const std::size_t t = ((std::size_t(f) * size + y / ratio) * size + x / ratio) * 3;
                for (int c = 0; c < 3; ++c) {
                    out.lum[t + std::size_t(c)] += wy * d[std::size_t(c)];
                    out.geo[t + std::size_t(c)] += o * d[std::size_t(c)];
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
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < size; ++y)
            for (std::uint32_t x = 0; x < size; ++x) {
                const std::size_t s = ((std::size_t(f) * size + y) * size + x) * 3;
                const std::size_t t = ((std::size_t(f) * out.size + y / 2) * out.size + x / 2) * 3;
                for (int c = 0; c < 3; ++c) {
                    out.lum[t + std::size_t(c)] += lum[s + std::size_t(c)];
                    out.geo[t + std::size_t(c)] += geo[s + std::size_t(c)];
                }
            }
    return out;
}

std::vector<Vec3> PrefilterSource::CentroidSums::directions(bool geometric) const {
    std::vector<Vec3> out(std::size_t(6) * size * size);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double* m = geometric ? &geo[i * 3] : &lum[i * 3];
        double len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        if (!(len > 1e-30)) {
            m = &geo[i * 3];
            len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        }
        out[i] = {float(m[0] / len), float(m[1] / len), float(m[2] / len)};
    }
    return out;
}

namespace {

constexpr std::size_t kLanes = 8;

// Structure-of-arrays copy of one source mip for the brute-force sums.
struct BruteTable {
    std::vector<float> dx, dy, dz, lr, lg, lb;  // luminance centroid, radiance * solid angle
    std::vector<float> gx, gy, gz, w;           // geometric centroid, solid angle (the normaliser)
    std::size_t count = 0;                      // real entries (the rest is zero padding)
};

BruteTable make_brute_table(const PrefilterSource& source, std::uint32_t size) {
    const CubeMap& m = source.mip(size);
    const std::vector<Vec3> dirs = source.centroids(size);
    const std::vector<Vec3> geo = source.geometric_centroids(size);
    const std::vector<float> omega = face_solid_angles(size);
    BruteTable t;
    const std::size_t count = m.texel_count();
    const std::size_t padded = (count + kLanes - 1) / kLanes * kLanes;
    for (auto* v : {&t.dx, &t.dy, &t.dz, &t.lr, &t.lg, &t.lb, &t.gx, &t.gy, &t.gz, &t.w}) v->assign(padded, 0.0f);
    for (std::size_t i = 0; i < count; ++i) {
        const float o = omega[i % (std::size_t(size) * size)];
        t.dx[i] = dirs[i][0], t.dy[i] = dirs[i][1], t.dz[i] = dirs[i][2];
        t.lr[i] = m.rgb[i * 3] * o, t.lg[i] = m.rgb[i * 3 + 1] * o, t.lb[i] = m.rgb[i * 3 + 2] * o;
        t.gx[i] = geo[i][0], t.gy[i] = geo[i][1], t.gz[i] = geo[i][2];
        t.w[i] = o;
    }
    return t;
}

// Four float lanes in one SIMD register (the GCC/Clang vector extension, SSE2 or NEON): each
// lane does the same IEEE operations in the same order as the scalar loop over lanes did, so the
// sums are bit-identical to it at a quarter of the instructions (GCC does not vectorise that
// loop by itself without -ffast-math).
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

F4 load4(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

F4 splat(float x) {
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

// Adds sum_j K(n.d_j) L_j over the texels [begin, end) of `t` (a multiple of kLanes apart) to
// sums[0..2] and, with kNormaliser, sum_j K(n.g_j) Omega_j to sums[3]: kLanes independent float
// partial sums per quantity (a fixed summation order), then added to the doubles lane 0 first.
template <bool kNormaliser>
void add_kernel_sums(const BruteTable& t, const KernelLanes& kernel, std::size_t begin, std::size_t end,
                     std::array<double, 4>& sums) {
    static_assert(kLanes == 8);
    F4 br[2] = {}, bg[2] = {}, bb[2] = {}, bw[2] = {};
    for (std::size_t j = begin; j < end; j += kLanes)
        for (std::size_t h = 0; h < 2; ++h) {
            const std::size_t o = j + 4 * h;
            const F4 k = kernel(&t.dx[o], &t.dy[o], &t.dz[o]);
            br[h] += k * load4(&t.lr[o]);
            bg[h] += k * load4(&t.lg[o]);
            bb[h] += k * load4(&t.lb[o]);
            if constexpr (kNormaliser) bw[h] += kernel(&t.gx[o], &t.gy[o], &t.gz[o]) * load4(&t.w[o]);
        }
    for (std::size_t l = 0; l < kLanes; ++l) {
        sums[0] += br[l / 4][l % 4], sums[1] += bg[l / 4][l % 4], sums[2] += bb[l / 4][l % 4];
        if constexpr (kNormaliser) sums[3] += bw[l / 4][l % 4];
    }
}

Vec3 brute_one(const BruteTable& t, const Vec3& n, float alpha2) {
    // The numerator places each texel's energy at its luminance centroid (exact first moment of a
    // sub-texel sun); the normaliser sum_j K(n.g_j) Omega_j uses the geometric centroids g_j, a
    // quadrature of int K that does not depend on the image. With the luminance centroids in both,
    // a large bright region with sharp edges biased the normaliser and the rough levels lost up
    // to 3% of their energy (WideFloatRange.exr); for a uniform texel the two coincide, so a
    // constant environment stays exactly constant.
    // Blocks of 512 texels (the table is padded to a multiple of kLanes with zero-weight texels)
    // are summed in float lanes, then accumulated in double (add_kernel_sums).
    std::array<double, 4> sums{};  // r, g, b, w
    const std::size_t count = t.w.size();
    constexpr std::size_t kBlock = 512;
    const KernelLanes kernel(n, alpha2);
    for (std::size_t start = 0; start < count; start += kBlock)
        add_kernel_sums<true>(t, kernel, start, std::min(count, start + kBlock), sums);
    const auto [r, g, b, w] = sums;
    if (!(w > 0)) return {0, 0, 0};
    return {float(r / w), float(g / w), float(b / w)};
}

// The split-off texels as a table (gx, gy, gz and w unused).
BruteTable make_split_table(const PrefilterSource& source) {
    BruteTable t;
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
Vec3 kernel_sums(const BruteTable& t, const Vec3& n, float alpha2) {
    std::array<double, 4> sums{};
    add_kernel_sums<false>(t, KernelLanes(n, alpha2), 0, t.dx.size(), sums);
    return {float(sums[0]), float(sums[1]), float(sums[2])};
}

}  // namespace

std::vector<Vec3> brute_force_directions(const PrefilterSource& source, std::uint32_t source_size,
                                         float roughness, const std::vector<Vec3>& directions) {
    const BruteTable table = make_brute_table(source, source_size);
    const float alpha = alpha_from_roughness(roughness);
    const float alpha2 = alpha * alpha;
    std::vector<Vec3> out(directions.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, directions.size(), 4), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i)
            out[i] = brute_one(table, directions[i], alpha2);
    });
    return out;
}

namespace {

CubeMap copy_level(const PrefilterSource& source, std::uint32_t size) {
    return source.mip(size);
}

// Brute levels smaller than this are evaluated on a finer grid and box filtered (see header).
std::uint32_t brute_eval_size(std::uint32_t size) {
    return size >= 32 ? size : std::max(16u, 2 * size);
}

CubeMap brute_level(const PrefilterSource& source, const LevelPlan& plan) {
    const BruteTable table = make_brute_table(source, plan.brute_source);
    const float alpha = alpha_from_roughness(plan.roughness);
    const float alpha2 = alpha * alpha;
    const std::uint32_t n = brute_eval_size(plan.size);
    CubeMap fine(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(6) * n * n, 8), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const int f = int(i / (std::size_t(n) * n));
            const auto y = std::uint32_t((i / n) % n);
            const auto x = std::uint32_t(i % n);
            const Vec3 v = brute_one(table, texel_direction(f, n, x, y), alpha2);
            for (int c = 0; c < 3; ++c) fine.rgb[i * 3 + std::size_t(c)] = v[std::size_t(c)];
        }
    });
    while (fine.size > plan.size) fine = downsample(fine);
    return fine;
}

constexpr std::uint32_t kMaxStrata = 16;

CubeMap importance_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality) {
    const float lod_bias = quality.lod_bias;
    const std::uint32_t grid = std::clamp(quality.footprint_grid, 1u, 4u);
    const std::uint32_t strata = grid * grid;
    const std::uint32_t split_grid = std::clamp(quality.split_grid, 1u, 4u);
    const float alpha = alpha_from_roughness(plan.roughness);
    const std::vector<LocalSample> samples = ggx_local_samples(alpha, plan.samples);
    const CubeSampler& sampler = source.sampler();
    const BruteTable split = make_split_table(source);
    const float alpha2 = alpha * alpha;
    const double z = prefilter_kernel_integral(double(alpha2));
    // log2 of the base texel's solid angle in unit direction l: (2 / n0)^2 |ma|^3, since the
    // area element of a face is dA / (1 + a^2 + b^2)^(3/2) and 1 + a^2 + b^2 = 1 / ma^2.
    const float log2_texel = 2.0f * std::log2(2.0f / float(sampler.base_size()));
    CubeMap out(plan.size);
    const std::uint32_t n = plan.size;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(6) * n), [&](const auto& range) {
        std::array<Vec3, kMaxStrata> normals, tangents, bitangents;
        std::array<float, kMaxStrata> area;
        for (std::size_t row = range.begin(); row != range.end(); ++row) {
            const int f = int(row / n);
            const auto y = std::uint32_t(row % n);
            for (std::uint32_t x = 0; x < n; ++x) {
                // The texel is the mean over its footprint: sample k is taken for the normal at
                // one sub-position of a grid x grid grid, weighted by that sub-cell's solid angle.
                for (std::uint32_t k = 0; k < strata; ++k) {
                    const float a =
                        2.0f * (float(x) + (float(k % grid) + 0.5f) / float(grid)) / float(n) - 1.0f;
                    const float b =
                        2.0f * (float(y) + (float(k / grid) + 0.5f) / float(grid)) / float(n) - 1.0f;
                    const float r2 = 1.0f + a * a + b * b;
                    area[k] = 1.0f / (r2 * std::sqrt(r2));
                    normals[k] = face_direction(f, a, b);
                    orthonormal_basis(normals[k], tangents[k], bitangents[k]);
                }
                double acc[3] = {0, 0, 0};
                double wsum = 0;
                for (std::size_t k = 0; k < samples.size(); ++k) {
                    const LocalSample& s = samples[k];
                    // Sample k = S q + r (S = strata, a power of two): r picks the coarse azimuth
                    // (the radical inverse's top bits) and q the polar angle, so (q + r) mod S
                    // gives every sub-position samples from every azimuth and polar angle.
                    const std::size_t j = (k / strata + k) % strata;
                    const Vec3& nd = normals[j];
                    const Vec3& t = tangents[j];
                    const Vec3& b = bitangents[j];
                    const Vec3 l = {t[0] * s.l[0] + b[0] * s.l[1] + nd[0] * s.l[2],
                                    t[1] * s.l[0] + b[1] * s.l[1] + nd[1] * s.l[2],
                                    t[2] * s.l[0] + b[2] * s.l[1] + nd[2] * s.l[2]};
                    const float ma = std::max({std::fabs(l[0]), std::fabs(l[1]), std::fabs(l[2])});
                    const float log2_omega_p = log2_texel + 3.0f * std::log2(ma);
                    const float lod = std::max(0.0f, 0.5f * (s.log2_solid_angle - log2_omega_p) + lod_bias);
                    const Vec3 v = sampler.trilinear(l, lod);
                    const double w = double(s.weight) * area[j];
                    for (int c = 0; c < 3; ++c) acc[c] += double(v[std::size_t(c)]) * w;
                    wsum += w;
                }
                float* q = &out.rgb[out.texel_index(f, x, y)];
                for (int c = 0; c < 3; ++c) q[c] = wsum > 0 ? float(acc[c] / wsum) : 0.0f;
                if (split.count > 0) {
                    // The split-off bright texels, exactly, averaged over sub-positions.
                    double sp[3] = {0, 0, 0}, sw = 0;
                    for (std::uint32_t k = 0; k < split_grid * split_grid; ++k) {
                        const float a = 2.0f *
                                            (float(x) + (float(k % split_grid) + 0.5f) / float(split_grid)) /
                                            float(n) -
                                        1.0f;
                        const float b = 2.0f *
                                            (float(y) + (float(k / split_grid) + 0.5f) / float(split_grid)) /
                                            float(n) -
                                        1.0f;
                        const float r2 = 1.0f + a * a + b * b;
                        const double wa = 1.0 / (r2 * std::sqrt(r2));
                        const Vec3 sums = kernel_sums(split, face_direction(f, a, b), alpha2);
                        for (int c = 0; c < 3; ++c) sp[c] += wa * sums[std::size_t(c)];
                        sw += wa;
                    }
                    for (int c = 0; c < 3; ++c) q[c] += float(sp[c] / (sw * z));
                }
            }
        }
    });
    return out;
}

}  // namespace

CubeMap prefilter_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality) {
    switch (plan.method) {
        case Method::Copy:
            return copy_level(source, plan.size);
        case Method::Brute:
            return brute_level(source, plan);
        case Method::Importance:
            return importance_level(source, plan, quality);
    }
    return {};
}

}  // namespace verve::ibl
