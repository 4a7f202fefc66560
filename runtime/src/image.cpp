#include "verve/runtime/image.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <limits>

namespace verve::runtime {

Result<void> write_png(const std::filesystem::path& path, const Image& image) {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out)
        return make_error("IoError", path.string() + ": cannot create a PNG writer", diag::ExitCode::Io);
    OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 4,
                         OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("png:compressionLevel", 9);
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.rgba.data()) ||
        !out->close())
        return make_error("IoError", path.string() + ": " + out->geterror(), diag::ExitCode::Io);
    return {};
}

Result<Image> read_png(const std::filesystem::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return make_error("IoError", path.string() + ": " + OIIO::geterror(), diag::ExitCode::Io);
    const OIIO::ImageSpec& spec = in->spec();
    Image image;
    image.width = static_cast<std::uint32_t>(spec.width);
    image.height = static_cast<std::uint32_t>(spec.height);
    image.rgba.assign(std::size_t{image.width} * image.height * 4, 255);
    const int channels = std::min(spec.nchannels, 4);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, image.rgba.data(), 4))
        return make_error("IoError", path.string() + ": " + in->geterror(), diag::ExitCode::Io);
    return image;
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
