// A linear RGB float image, the sanitising pass and luminance compression.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/gen_demo_hdr/float_buffer.h"

namespace verve::ibl {

// width * height RGB float texels, rows top first. Colour space: linear Rec.709 primaries (the
// working space) once it leaves the loader.
struct Image {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    FloatBuffer rgb;  // width * height * 3

    Image() = default;
    Image(std::uint32_t w, std::uint32_t h) : width(w), height(h), rgb(std::size_t(w) * h * 3, 0.0f) {}
    // The texels uninitialised: for a decoder or stage that writes every one (float_buffer.h).
    Image(std::uint32_t w, std::uint32_t h, Uninitialised) : width(w), height(h), rgb(std::size_t(w) * h * 3) {}
};

// Rec.709 / sRGB luminance weights (ITU-R BT.709-6, item 3.2).
inline float luminance(float r, float g, float b) {
    return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

// Texels counted by `sanitize`: a texel counts once per category it falls in.
struct SanitizeCounts {
    std::uint64_t nan = 0;       // a NaN channel: that channel becomes 0
    std::uint64_t inf = 0;       // a +-Inf channel: that channel becomes 0 (an Inf is a broken texel,
                                 // not a very bright one; keeping it would poison every level)
    std::uint64_t negative = 0;  // a negative finite channel: that channel becomes 0
    std::uint64_t total() const { return nan + inf + negative; }
};

// Replaces every NaN, +-Inf and negative channel by 0, in place, and counts the texels touched.
SanitizeCounts sanitize(Image& image);

// Compresses by luminance: a texel whose luminance exceeds `max_luminance` (> 0) is scaled, all
// three channels by the same factor, to exactly that luminance, which keeps its chromaticity.
// Returns how many texels were scaled.
std::uint64_t clamp_luminance(Image& image, float max_luminance);

}  // namespace verve::ibl
