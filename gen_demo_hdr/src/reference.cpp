// Brute-force reference and error metrics of a prefiltered level (see reference.h).
#include "verve/gen_demo_hdr/reference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "kernel_sums.h"
#include "verve/gen_demo_hdr/ggx.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

std::uint32_t reference_source_size(std::uint32_t source_size, float roughness) {
    const double fwhm = lobe_fwhm(roughness);
    // Texel angle at a face centre is 2 / q radians.
    std::uint32_t q = kReferenceMinSource;
    while (q < source_size && 2.0 / q > fwhm / kReferenceTexelsPerFwhm) q *= 2;
    return std::min(q, source_size);
}

LevelReference make_reference(const PrefilterSource& source, std::uint32_t n, float roughness,
                              std::uint32_t max_texels) {
    LevelReference ref;
    ref.size = n;
    ref.roughness = roughness;
    const CubeMap& mip = source.mip(n);
    const std::size_t total = mip.texel_count();
    if (total <= max_texels) {
        for (std::size_t i = 0; i < total; ++i) ref.texels.push_back(i), ref.weights.push_back(1.0);
    } else {
        std::vector<std::size_t> order(total);
        std::iota(order.begin(), order.end(), 0);
        auto lum = [&](std::size_t i) { return luminance(mip.rgb[i * 3], mip.rgb[i * 3 + 1], mip.rgb[i * 3 + 2]); };
        const std::size_t bright = max_texels / 3;
        std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(bright), order.end(),
                          [&](std::size_t a, std::size_t b) {
                              const float la = lum(a), lb = lum(b);
                              return la != lb ? la > lb : a < b;
                          });
        std::vector<char> taken(total, 0);
        for (std::size_t k = 0; k < bright; ++k) {
            ref.texels.push_back(order[k]), ref.weights.push_back(1.0);
            taken[order[k]] = 1;
        }
        // The rest: walk the texels with a stride coprime to 6 * 4^k (odd, not a multiple of 3).
        const double weight = double(total - bright) / double(max_texels - bright);
        std::size_t stride = (2654435761u % total) | 1u;
        if (stride % 3 == 0) stride += 2;
        std::size_t at = 0;
        for (std::size_t k = 0; k < total && ref.texels.size() < max_texels; ++k) {
            at = (at + stride) % total;
            if (!taken[at]) {
                taken[at] = 1;
                ref.texels.push_back(at), ref.weights.push_back(weight);
            }
        }
    }
    ref.values.resize(ref.texels.size());
    if (roughness <= 0.0f) {
        for (std::size_t i = 0; i < ref.texels.size(); ++i)
            for (int c = 0; c < 3; ++c) ref.values[i][std::size_t(c)] = mip.rgb[ref.texels[i] * 3 + std::size_t(c)];
        return ref;
    }
    std::vector<Vec3> dirs;
    dirs.reserve(ref.texels.size());
    for (const std::size_t texel : ref.texels) {
        const int f = int(texel / (std::size_t(n) * n));
        dirs.push_back(texel_direction(f, n, std::uint32_t(texel % n), std::uint32_t((texel / n) % n)));
    }
    ref.source_size = reference_source_size(source.mips().front().size, roughness);
    ref.values = reference_values(source.mip(ref.source_size), roughness, dirs);
    return ref;
}

std::vector<Vec3> reference_values(const CubeMap& source, float roughness, const std::vector<Vec3>& directions) {
    // Every source texel at its centre direction, with radiance x solid angle and solid angle:
    // the numerator and the normaliser of one quadrature (a constant stays exactly constant).
    const std::uint32_t q = source.size;
    const std::vector<float> omega = face_solid_angles(q);
    detail::KernelTable t;
    t.count = source.texel_count();
    const std::size_t padded = (t.count + detail::kLanes - 1) / detail::kLanes * detail::kLanes;
    for (auto* v : {&t.dx, &t.dy, &t.dz, &t.lr, &t.lg, &t.lb, &t.gx, &t.gy, &t.gz, &t.w}) v->assign(padded, 0.0f);
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < q; ++y)
            for (std::uint32_t x = 0; x < q; ++x) {
                const std::size_t i = (std::size_t(f) * q + y) * q + x;
                const Vec3 d = texel_direction(f, q, x, y);
                const float o = omega[std::size_t(y) * q + x];
                t.dx[i] = t.gx[i] = d[0], t.dy[i] = t.gy[i] = d[1], t.dz[i] = t.gz[i] = d[2];
                t.lr[i] = source.rgb[i * 3] * o, t.lg[i] = source.rgb[i * 3 + 1] * o;
                t.lb[i] = source.rgb[i * 3 + 2] * o, t.w[i] = o;
            }
    const float alpha = alpha_from_roughness(roughness);
    std::vector<Vec3> out(directions.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, directions.size(), 1), [&](const auto& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
            // Float lanes per block of 1024 texels, accumulated in double in texel order.
            std::array<double, 4> sums{};
            const detail::KernelLanes kernel(directions[k], alpha * alpha);
            for (std::size_t start = 0; start < padded; start += 1024)
                detail::add_kernel_sums<true>(t, kernel, start, std::min(padded, start + 1024), sums);
            out[k] = sums[3] > 0 ? Vec3{float(sums[0] / sums[3]), float(sums[1] / sums[3]), float(sums[2] / sums[3])}
                                 : Vec3{0, 0, 0};
        }
    });
    return out;
}

LevelError compare_to_reference(const LevelReference& ref, const CubeMap& output, double mean_source_luminance) {
    LevelError err;
    const std::uint32_t n = output.size;
    const std::vector<float> omega = face_solid_angles(n);
    const double eps = 0.01 * mean_source_luminance + 1e-30;
    double num = 0, den = 0;
    std::vector<std::pair<double, double>> stops;  // (error in stops, weight)
    for (std::size_t i = 0; i < ref.texels.size(); ++i) {
        const float* o = &output.rgb[ref.texels[i] * 3];
        const double y = luminance(o[0], o[1], o[2]);
        const double yr = luminance(ref.values[i][0], ref.values[i][1], ref.values[i][2]);
        const double w = ref.weights[i] * omega[ref.texels[i] % (std::size_t(n) * n)];
        num += w * (y - yr) * (y - yr);
        den += w * yr * yr;
        stops.emplace_back(std::fabs(std::log2((y + eps) / (yr + eps))), w);
    }
    err.rel_rmse = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
    std::sort(stops.begin(), stops.end());
    double total = 0;
    for (const auto& s : stops) total += s.second;
    double run = 0;
    for (const auto& s : stops) {
        run += s.second;
        err.p999_stops = s.first;
        if (run >= 0.999 * total) break;
    }
    err.texels_compared = std::uint32_t(ref.texels.size());
    return err;
}

}  // namespace verve::ibl
