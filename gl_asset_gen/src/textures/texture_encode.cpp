// Texture encodings (see texture_encode.h).
#include "verve/gl_asset_gen/textures/texture_encode.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "verve/formats/texture_codec.h"
#include "verve/formats/texture_mips.h"

namespace verve::gl_asset_gen {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint32_t full_chain(std::uint32_t w, std::uint32_t h) {
    std::uint32_t n = 1;
    for (std::uint32_t m = std::max(w, h); m > 1; m >>= 1) ++n;
    return n;
}

const char* role_name(ColorRole role) {
    return role == ColorRole::Srgb ? "srgb" : role == ColorRole::Normal ? "normal" : "linear";
}

// A candidate encoding of level 0 and the error of its decoded texels.
struct Candidate {
    std::vector<std::uint8_t> file;
    bool lossless = false;
    double error = 0;  // normal: RMS degrees; else PSNR
    bool in_budget = true;
};

fmt::Result<Candidate> try_webp(const std::vector<std::uint8_t>& level0, std::uint32_t w, std::uint32_t h,
                                ColorRole role, bool lossless, int quality) {
    vmesh::WebpSettings settings;
    settings.lossless = lossless;
    settings.quality = lossless ? 70 : quality;  // lossless: libwebp's effort (its default is 75; 70 is faster)
    auto file = vmesh::encode_webp(level0, w, h, settings);
    if (!file) return file.error();
    Candidate c;
    c.file = std::move(*file);
    c.lossless = lossless;
    if (lossless || role == ColorRole::Srgb) return c;  // colour maps have no budget: Q is the user's
    auto decoded = vmesh::decode_level(vmesh::ImageFormat::Webp, c.file, w, h);
    if (!decoded) return decoded.error();
    if (role == ColorRole::Normal) {
        c.error = normal_rms_degrees(*decoded, level0);
        c.in_budget = c.error <= kNormalBudgetDegrees;
    } else {
        c.error = rgba8_error(*decoded, level0).psnr;
        c.in_budget = c.error >= kDataBudgetPsnr;
    }
    return c;
}

}  // namespace

Rgba8Error rgba8_error(std::span<const std::uint8_t> a, std::span<const std::uint8_t> reference) {
    Rgba8Error e;
    double sum = 0;
    for (std::size_t i = 0; i < a.size() && i < reference.size(); ++i) {
        const int d = std::abs(int{a[i]} - int{reference[i]});
        e.max_error = std::max<std::uint32_t>(e.max_error, static_cast<std::uint32_t>(d));
        if (i % 4 != 3) sum += double(d) * d;
    }
    const double count = static_cast<double>(a.size() / 4 * 3);
    const double mse = count > 0 ? sum / count : 0;
    e.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
    return e;
}

double normal_rms_degrees(std::span<const std::uint8_t> a, std::span<const std::uint8_t> reference) {
    double sum = 0;
    const std::size_t texels = std::min(a.size(), reference.size()) / 4;
    for (std::size_t t = 0; t < texels; ++t) {
        double u[3], v[3], lu = 0, lv = 0;
        for (int c = 0; c < 3; ++c) {
            u[c] = a[t * 4 + c] / 127.5 - 1.0;
            v[c] = reference[t * 4 + c] / 127.5 - 1.0;
            lu += u[c] * u[c];
            lv += v[c] * v[c];
        }
        if (lu < 1e-12 || lv < 1e-12) continue;
        const double cosine = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / std::sqrt(lu * lv);
        const double angle = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / kPi;
        sum += angle * angle;
    }
    return texels > 0 ? std::sqrt(sum / static_cast<double>(texels)) : 0;
}

fmt::Result<vmesh::Texture> encode_texture(const std::vector<std::uint8_t>& level0, std::uint32_t width,
                                           std::uint32_t height, ColorRole role, const Options& options,
                                           TextureReport& report) {
    vmesh::Texture t;
    t.width = width;
    t.height = height;
    t.srgb = role == ColorRole::Srgb;
    t.unit_vectors = role == ColorRole::Normal;
    t.level_count = full_chain(width, height);
    report.role = role_name(role);
    report.width = width;
    report.height = height;
    report.levels = t.level_count;

    const bool webp_fits = std::max(width, height) <= vmesh::kWebpMaxEdge;
    if (options.texture_codec == TextureCodec::Png || !webp_fits) {
        auto png = vmesh::encode_png(level0, width, height);
        if (!png) return png.error();
        t.encoding = vmesh::TextureEncoding::Png;
        t.stored.push_back(std::move(*png));
        report.encoding = "png";
        report.reason = webp_fits ? "--texture-encoding png" : "an edge exceeds WebP's 16383 texels";
    } else {
        // Colour maps: quality Q. Data maps: the first of Q - kDataQualityStep, Q, lossless whose
        // measured level-0 error is within the budget (a data map's error is no matter of taste).
        std::vector<int> qualities{options.texture_quality};
        if (role != ColorRole::Srgb && options.texture_quality > 0)
            qualities.insert(qualities.begin(), std::max(0, options.texture_quality - kDataQualityStep));
        std::optional<Candidate> chosen;
        int quality = -1;
        for (int q : qualities) {
            auto lossy = try_webp(level0, width, height, role, false, q);
            if (!lossy) return lossy.error();
            report.lossy_error = role == ColorRole::Srgb ? 0 : lossy->error;
            if (lossy->in_budget) {
                chosen = std::move(*lossy);
                quality = q;
                break;
            }
        }
        report.reason = role == ColorRole::Srgb ? "colour map: lossy at the requested quality"
                        : chosen                ? "the lowest quality tried whose error is within the data-map budget"
                                                : "lossy error over the data-map budget at every quality tried";
        if (!chosen || std::uint64_t{width} * height <= kTryBothTexels) {
            auto lossless = try_webp(level0, width, height, role, true, 0);
            if (!lossless) return lossless.error();
            if (!chosen || lossless->file.size() <= chosen->file.size()) {
                if (chosen) report.reason = "lossless is smaller than lossy";
                chosen = std::move(*lossless);
            }
        }
        report.encoding = chosen->lossless ? "webp-lossless" : "webp-lossy";
        report.quality = chosen->lossless ? -1 : quality;
        t.stored.push_back(std::move(chosen->file));
        t.encoding = vmesh::TextureEncoding::Webp;
    }
    for (const auto& f : t.stored) report.bytes += f.size();
    return t;
}

void measure_levels(const vmesh::Texture& encoded, const vmesh::Texture& raw, TextureReport& report) {
    const vmesh::ImageFormat format =
        encoded.encoding == vmesh::TextureEncoding::Png ? vmesh::ImageFormat::Png : vmesh::ImageFormat::Webp;
    std::vector<std::uint8_t> level;
    for (std::uint32_t l = 0; l < encoded.level_count && l < raw.mips.size(); ++l) {
        const std::uint32_t w = std::max(1u, encoded.width >> l), h = std::max(1u, encoded.height >> l);
        LevelError e;
        e.level = l;
        e.width = w;
        e.height = h;
        e.stored = l < encoded.stored.size();
        if (e.stored) {
            e.bytes = encoded.stored[l].size();
            auto decoded = vmesh::decode_level(format, encoded.stored[l], w, h);
            if (!decoded) return;  // the file was just encoded: cannot happen short of memory
            level = std::move(*decoded);
        } else {
            level = vmesh::next_mip_level(level, std::max(1u, encoded.width >> (l - 1)),
                                          std::max(1u, encoded.height >> (l - 1)),
                                          encoded.srgb           ? vmesh::MipFilter::Srgb
                                          : encoded.unit_vectors ? vmesh::MipFilter::UnitVector
                                                                 : vmesh::MipFilter::Linear);
        }
        const Rgba8Error err = rgba8_error(level, raw.mips[l]);
        e.psnr = err.psnr;
        e.max_error = err.max_error;
        report.errors.push_back(e);
    }
}

}  // namespace verve::gl_asset_gen
