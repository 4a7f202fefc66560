// 8-bit RGBA images (sRGB-encoded colour, rows top first) and their comparison.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "verve/runtime/error.h"

namespace verve::runtime {

struct Image {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 is the top of the picture

    const std::uint8_t* pixel(std::uint32_t x, std::uint32_t y) const {
        return &rgba[(std::size_t{y} * width + x) * 4];
    }
};

// PNG (RGBA, 8 bits) through formats/' codec (texture_codec.h). Errors carry formats/' code, the
// file and, for an invalid PNG, the byte offset: IoError (exit 3) when the file cannot be read or
// written, BadValue (exit 1) for a file that is no PNG or does not decode, BadValue (exit 4) for an
// image write_png's encoder refuses (a size outside 1..16384: the callers check it first).
Result<void> write_png(const std::filesystem::path& path, const Image& image);
Result<Image> read_png(const std::filesystem::path& path);

// Peak signal-to-noise ratio over R, G, B in dB (infinity for identical images); the images must
// have the same size (returns 0 otherwise).
double psnr(const Image& a, const Image& b);

// Number of pixels whose RGB differs at all.
std::size_t differing_pixels(const Image& a, const Image& b);

// Tiles equally sized images left to right, top to bottom, `columns` per row (a contact sheet).
Image contact_sheet(const std::vector<Image>& tiles, std::uint32_t columns);

// sRGB transfer function, decoded: an 8-bit sRGB value to linear [0, 1].
float srgb_to_linear(std::uint8_t v);

}  // namespace verve::runtime
