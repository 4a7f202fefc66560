// Brute-force reference and error metrics of a prefiltered level (see reference.h).
#include "verve/gen_demo_hdr/reference.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "verve/gen_demo_hdr/ggx.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

std::uint32_t reference_source_size(std::uint32_t source_size, float roughness) {
    const double alpha = alpha_from_roughness(roughness);
    const double fwhm = 4.0 * std::atan(alpha * std::sqrt(std::sqrt(2.0) - 1.0));
    // Texel angle at a face centre is 2 / q radians.
    std::uint32_t q = 32;
    while (q < source_size && 2.0 / q > fwhm / 24.0) q *= 2;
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
        auto lum = [&](std::size_t i) {
            return luminance(mip.rgb[i * 3], mip.rgb[i * 3 + 1], mip.rgb[i * 3 + 2]);
        };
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
            for (int c = 0; c < 3; ++c)
                ref.values[i][std::size_t(c)] = mip.rgb[ref.texels[i] * 3 + std::size_t(c)];
        return ref;
    }
    const std::uint32_t sub = n <= 16 ? std::max(3u, 16u / n) : 2;
    std::vector<Vec3> dirs;
    std::vector<float> area;
    for (const std::size_t texel : ref.texels) {
        const int f = int(texel / (std::size_t(n) * n));
        const auto y = std::uint32_t((texel / n) % n);
        const auto x = std::uint32_t(texel % n);
        for (std::uint32_t j = 0; j < sub; ++j)
            for (std::uint32_t i = 0; i < sub; ++i) {
                const float a = 2.0f * (float(x) + (float(i) + 0.5f) / float(sub)) / float(n) - 1.0f;
                const float b = 2.0f * (float(y) + (float(j) + 0.5f) / float(sub)) / float(n) - 1.0f;
                const float r2 = 1.0f + a * a + b * b;
                area.push_back(1.0f / (r2 * std::sqrt(r2)));
                dirs.push_back(face_direction(f, a, b));
            }
    }
    ref.source_size = reference_source_size(source.mips().front().size, roughness);
    const std::vector<Vec3> vals = brute_force_directions(source, ref.source_size, roughness, dirs);
    const std::size_t per = std::size_t(sub) * sub;
    for (std::size_t i = 0; i < ref.texels.size(); ++i) {
        double acc[3] = {0, 0, 0}, w = 0;
        for (std::size_t k = 0; k < per; ++k) {
            for (int c = 0; c < 3; ++c)
                acc[c] += double(vals[i * per + k][std::size_t(c)]) * area[i * per + k];
            w += area[i * per + k];
        }
        for (int c = 0; c < 3; ++c) ref.values[i][std::size_t(c)] = float(acc[c] / w);
    }
    return ref;
}

LevelError compare_to_reference(const LevelReference& ref, const CubeMap& output,
                                double mean_source_luminance) {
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
