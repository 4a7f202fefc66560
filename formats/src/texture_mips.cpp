// The mip filter of .vmesh textures (texture_mips.h).
#include "verve/formats/texture_mips.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace verve::vmesh {

float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : static_cast<float>(std::pow((static_cast<double>(c) + 0.055) / 1.055, 2.4));
}

float linear_to_srgb(float c) {
    return c <= 0.0031308f ? c * 12.92f
                           : static_cast<float>(1.055 * std::pow(static_cast<double>(c), 1.0 / 2.4) - 0.055);
}

std::uint8_t quantize_unorm8(float v) {
    const float c = std::clamp(v, 0.0f, 1.0f);
    return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

std::vector<std::vector<BoxTap>> box_taps(std::uint32_t s, std::uint32_t d) {
    std::vector<std::vector<BoxTap>> taps(d);
    const double ratio = static_cast<double>(s) / d;
    for (std::uint32_t i = 0; i < d; ++i) {
        const double lo = i * ratio, hi = (i + 1) * ratio;
        for (auto k = static_cast<std::uint32_t>(std::floor(lo)); k < s && k < hi; ++k) {
            const double w = std::min<double>(hi, k + 1) - std::max<double>(lo, k);
            if (w > 1e-9) taps[i].push_back({k, static_cast<float>(w / ratio)});
        }
    }
    return taps;
}

void encode_working_row(const float* working, std::size_t texels, MipFilter filter, std::uint8_t* out) {
    for (std::size_t t = 0; t < texels; ++t) {
        const float* w = working + t * 4;
        std::uint8_t* o = out + t * 4;
        float v[3] = {w[0], w[1], w[2]};
        if (filter == MipFilter::UnitVector) {
            const double len = std::sqrt(double{v[0]} * v[0] + double{v[1]} * v[1] + double{v[2]} * v[2]);
            if (len > 1e-12) {
                for (float& c : v) c = static_cast<float>(c / len);
            } else {
                v[0] = 0;
                v[1] = 0;
                v[2] = 1;
            }
            for (float& c : v) c = c * 0.5f + 0.5f;
        } else if (filter == MipFilter::Srgb) {
            for (float& c : v) c = linear_to_srgb(std::clamp(c, 0.0f, 1.0f));
        }
        for (int c = 0; c < 3; ++c) o[c] = quantize_unorm8(v[c]);
        o[3] = quantize_unorm8(w[3]);
    }
}

std::vector<std::uint8_t> next_mip_level(std::span<const std::uint8_t> level, std::uint32_t width, std::uint32_t height,
                                         MipFilter filter) {
    // 8-bit value -> working space, per channel kind (RGB in the filter's space, alpha linear).
    std::array<float, 256> rgb{}, alpha{};
    for (int i = 0; i < 256; ++i) {
        const float c = static_cast<float>(i) / 255.0f;
        alpha[i] = c;
        rgb[i] = filter == MipFilter::Srgb ? srgb_to_linear(c) : filter == MipFilter::UnitVector ? c * 2.0f - 1.0f : c;
    }
    const std::uint32_t dw = std::max(1u, width >> 1), dh = std::max(1u, height >> 1);
    const auto tx = box_taps(width, dw), ty = box_taps(height, dh);
    std::vector<std::uint8_t> out(std::size_t{dw} * dh * 4);
    std::vector<float> source(std::size_t{width} * 4), row(std::size_t{dw} * 4), sum(std::size_t{dw} * 4);
    for (std::uint32_t y = 0; y < dh; ++y) {
        std::fill(sum.begin(), sum.end(), 0.0f);
        for (const BoxTap& vt : ty[y]) {
            // The source row in working space, filtered horizontally (rows first, then columns).
            const std::uint8_t* in = level.data() + std::size_t{vt.src} * width * 4;
            for (std::size_t i = 0; i < source.size(); i += 4) {
                source[i] = rgb[in[i]];
                source[i + 1] = rgb[in[i + 1]];
                source[i + 2] = rgb[in[i + 2]];
                source[i + 3] = alpha[in[i + 3]];
            }
            std::fill(row.begin(), row.end(), 0.0f);
            for (std::uint32_t x = 0; x < dw; ++x) {
                float* o = &row[std::size_t{x} * 4];
                for (const BoxTap& ht : tx[x]) {
                    const float* i = &source[std::size_t{ht.src} * 4];
                    for (int c = 0; c < 4; ++c) o[c] += ht.weight * i[c];
                }
            }
            for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += vt.weight * row[k];
        }
        encode_working_row(sum.data(), dw, filter, out.data() + std::size_t{y} * dw * 4);
    }
    return out;
}

}  // namespace verve::vmesh
