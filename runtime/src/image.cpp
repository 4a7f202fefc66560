#include "verve/runtime/image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "verve/formats/file_io.h"
#include "verve/formats/texture_codec.h"

namespace verve::runtime {

// PNG through formats/' libpng codec (the one that writes .vmesh texture levels), not
// OpenImageIO: vpreview then starts without OpenImageIO's few hundred shared libraries, whose
// symbol binding cost about half a second of CPU per run, more than a small preview's frame.

Result<void> write_png(const std::filesystem::path& path, const Image& image) {
    auto png = vmesh::encode_png(image.rgba, image.width, image.height);
    if (!png) {
        // The sizes were checked before rendering (the turntable's sheet too): a refused image is a bug.
        diag::Error e = diag::to_error(png.error(), path.string());
        e.exit = diag::ExitCode::Internal;
        e.offset.reset();  // an image in memory, not a byte of the file
        return e;
    }
    if (auto w = fmt::write_file_atomic(path, *png); !w) return diag::to_error(w.error(), path.string());
    return {};
}

Result<Image> read_png(const std::filesystem::path& path) {
    auto bytes = fmt::read_file(path, std::uint64_t{1} << 30);
    if (!bytes) return diag::to_error(bytes.error(), path.string());
    auto decoded = vmesh::decode_png_file(*bytes);
    if (!decoded) return diag::to_error(decoded.error(), path.string());
    return Image{decoded->width, decoded->height, std::move(decoded->rgba)};
}

double psnr(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) return 0;
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = static_cast<double>(a.rgba[i]) - static_cast<double>(b.rgba[i]);
        sum += d * d;
        ++n;
    }
    if (sum == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / (sum / static_cast<double>(n)));
}

std::size_t differing_pixels(const Image& a, const Image& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 3 < a.rgba.size() && i + 3 < b.rgba.size(); i += 4)
        if (a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2]) ++n;
    return n;
}

Image contact_sheet(const std::vector<Image>& tiles, std::uint32_t columns) {
    Image sheet;
    if (tiles.empty() || columns == 0) return sheet;
    const std::uint32_t w = tiles[0].width, h = tiles[0].height;
    const auto count = static_cast<std::uint32_t>(tiles.size());
    const std::uint32_t rows = (count + columns - 1) / columns;
    sheet.width = w * std::min(columns, count);
    sheet.height = h * rows;
    sheet.rgba.assign(std::size_t{sheet.width} * sheet.height * 4, 0);
    for (std::uint32_t t = 0; t < count; ++t) {
        const std::uint32_t ox = (t % columns) * w, oy = (t / columns) * h;
        for (std::uint32_t y = 0; y < h; ++y)
            std::copy_n(&tiles[t].rgba[std::size_t{y} * w * 4], std::size_t{w} * 4,
                        &sheet.rgba[(std::size_t{oy + y} * sheet.width + ox) * 4]);
    }
    for (std::size_t i = 3; i < sheet.rgba.size(); i += 4) sheet.rgba[i] = 255;
    return sheet;
}

float srgb_to_linear(std::uint8_t v) {
    const float c = static_cast<float>(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace verve::runtime
