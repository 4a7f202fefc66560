// vinspect for .venv.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "json_parts.h"
#include "verve/formats/half.h"

namespace verve::inspect {

namespace {

using namespace venv;

// Solid angle of the cube-face texel (i, j) of an n x n face: the face spans [-1, 1]^2 at distance
// 1, and the solid angle of the rectangle [x0, x1] x [y0, y1] is A(x1,y1) - A(x0,y1) - A(x1,y0) + A(x0,y0)
// with A(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)).
double texel_solid_angle(std::uint32_t i, std::uint32_t j, std::uint32_t n) {
    auto area = [](double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); };
    const double x0 = 2.0 * i / n - 1.0, x1 = 2.0 * (i + 1) / n - 1.0;
    const double y0 = 2.0 * j / n - 1.0, y1 = 2.0 * (j + 1) / n - 1.0;
    return area(x1, y1) - area(x0, y1) - area(x1, y0) + area(x0, y0);
}

struct ChannelStats {
    std::array<double, 3> min{}, max{}, mean{};
};

// Stats and texels are reported as radiance: the stored half times the file's radiance scale.
ChannelStats level_stats(const Level& level, float scale) {
    ChannelStats s;
    s.min.fill(std::numeric_limits<double>::infinity());
    s.max.fill(-std::numeric_limits<double>::infinity());
    double weight_sum = 0;
    const std::uint32_t n = level.size;
    for (std::size_t f = 0; f < kFaceCount; ++f)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const double w = texel_solid_angle(x, y, n);
                weight_sum += w;
                const std::size_t base = ((f * n + y) * n + x) * 4;
                for (std::size_t c = 0; c < 3; ++c) {
                    const double v = double(fmt::half_to_float(level.texels[base + c])) * scale;
                    s.min[c] = std::min(s.min[c], v);
                    s.max[c] = std::max(s.max[c], v);
                    s.mean[c] += v * w;
                }
            }
    for (double& m : s.mean) m /= weight_sum;
    return s;
}

Json faces_json(const Level& level, float scale) {
    Json faces = Json::array();
    const std::uint32_t n = level.size;
    for (std::size_t f = 0; f < kFaceCount; ++f) {
        Json rows = Json::array();
        for (std::uint32_t y = 0; y < n; ++y) {
            Json row = Json::array();
            for (std::uint32_t x = 0; x < n; ++x) {
                const std::size_t base = ((f * n + y) * n + x) * 4;
                row.push_back({fmt::half_to_float(level.texels[base]) * scale,
                               fmt::half_to_float(level.texels[base + 1]) * scale,
                               fmt::half_to_float(level.texels[base + 2]) * scale});
            }
            rows.push_back(std::move(row));
        }
        faces.push_back(std::move(rows));
    }
    return faces;
}

}  // namespace

Json venv_json(const Environment& env, const Options& options) {
    Json j = format_head("venv", venv::kVersion.major, env.minor_version);
    j["face_size"] = env.face_size;
    j["radiance_scale"] = env.radiance_scale;
    j["fast"] = env.fast;
    j["roughness_mapping"] = roughness_mapping_name(env.mapping);
    Json mips = Json::array();
    for (const Level& level : env.levels) {
        const ChannelStats s = level_stats(level, env.radiance_scale);
        Json m = {{"size", level.size},
                  {"roughness", level.roughness},
                  {"samples", level.samples},
                  {"min", s.min},
                  {"max", s.max},
                  {"mean", s.mean}};
        if (options.data) m["faces"] = faces_json(level, env.radiance_scale);
        mips.push_back(std::move(m));
    }
    j["mips"] = mips;
    j["sh"] = env.sh;
    j["sh_convention"] = sh_convention_name(env.sh_convention);
    j["sh_window"] = env.sh_window;
    j["source"] = {{"width", env.source.width},
                   {"height", env.source.height},
                   {"nan_count", env.source.nan_count},
                   {"inf_count", env.source.inf_count},
                   {"negative_count", env.source.negative_count},
                   {"max_luminance", env.source.max_luminance},
                   {"mean_luminance", env.source.mean_luminance},
                   {"clamp_luminance", env.source.clamp_luminance}};
    if (env.dfg.size == 0) {
        j["dfg"] = nullptr;
    } else {
        Json d = {{"size", env.dfg.size}, {"encoding", "rg16f"}};
        if (options.data) {
            Json texels = Json::array();
            for (std::size_t k = 0; k + 1 < env.dfg.texels.size(); k += 2)
                texels.push_back({fmt::half_to_float(env.dfg.texels[k]), fmt::half_to_float(env.dfg.texels[k + 1])});
            d["texels"] = texels;
        }
        j["dfg"] = d;
    }
    return j;
}

std::string venv_summary(const Environment& env) {
    std::ostringstream out;
    out << "venv " << venv::kVersion.major << "." << env.minor_version << ": " << env.face_size << "^2 cube, "
        << env.levels.size() << " levels (" << (env.fast ? "fast" : "full") << " build), radiance scale "
        << env.radiance_scale << ", SH " << sh_convention_name(env.sh_convention)
        << (env.dfg.size ? ", DFG table " + std::to_string(env.dfg.size) : "") << "\n";
    out << "  source " << env.source.width << "x" << env.source.height << ", max luminance " << env.source.max_luminance
        << ", " << env.source.nan_count << " NaN, " << env.source.inf_count << " Inf, " << env.source.negative_count
        << " negative texels\n";
    for (std::size_t i = 0; i < env.levels.size(); ++i) {
        const Level& l = env.levels[i];
        const ChannelStats s = level_stats(l, env.radiance_scale);
        out << "  level " << i << ": " << l.size << "^2, roughness " << l.roughness << ", " << l.samples
            << " samples, mean " << s.mean[0] << " " << s.mean[1] << " " << s.mean[2] << "\n";
    }
    return out.str();
}

}  // namespace verve::inspect
