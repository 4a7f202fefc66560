// OpenImageIO input and output of environment images (see load.h).
#include "verve/gen_demo_hdr/load.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>

namespace verve::ibl {

Result<LoadedImage> load_image(const std::filesystem::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        const std::string why = OIIO::geterror();
        return Error{diag::ExitCode::Io, "UnreadableImage", "cannot open the image (" + why + ")"};
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth != 1)
        return Error{diag::ExitCode::InvalidInput, "EmptyImage", "the image has no pixels"};
    const int nch = spec.nchannels;
    // Channel indices of R, G, B: by name where the file names them, else the first three.
    int idx[3] = {0, std::min(1, nch - 1), std::min(2, nch - 1)};
    if (nch < 3) idx[1] = idx[2] = 0;
    for (int c = 0; c < nch; ++c) {
        const std::string& name = spec.channelnames[std::size_t(c)];
        if (name == "R" || name == "r") idx[0] = c;
        if (name == "G" || name == "g") idx[1] = c;
        if (name == "B" || name == "b") idx[2] = c;
    }
    std::vector<float> pixels(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(nch));
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, pixels.data())) {
        return Error{diag::ExitCode::Io, "UnreadableImage",
                     "cannot decode the pixels (" + in->geterror() + ")"};
    }
    LoadedImage out;
    out.image = Image(std::uint32_t(spec.width), std::uint32_t(spec.height));
    const std::size_t texels = std::size_t(spec.width) * std::size_t(spec.height);
    for (std::size_t i = 0; i < texels; ++i)
        for (int c = 0; c < 3; ++c)
            out.image.rgb[i * 3 + std::size_t(c)] = pixels[i * std::size_t(nch) + std::size_t(idx[c])];
    out.format = in->format_name();
    out.compression = spec.get_string_attribute("compression");
    if (const OIIO::ParamValue* p =
            spec.find_attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8))) {
        const float* v = static_cast<const float*>(p->data());
        Chromaticities c;
        for (int i = 0; i < 8; ++i) c[std::size_t(i)] = v[i];
        out.metadata_space = ColorSpace{"exr_chromaticities", c, false};
    } else if (auto named = color_space_by_name(spec.get_string_attribute("oiio:ColorSpace"))) {
        out.metadata_space = named;
    }
    in->close();
    return out;
}

Result<bool> save_image(const std::filesystem::path& path, const Image& image) {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) return Error{diag::ExitCode::Io, "UnwritableImage", "no writer for this file type"};
    OIIO::ImageSpec spec(int(image.width), int(image.height), 3, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", "zip");
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, image.rgb.data()) ||
        !out->close())
        return Error{diag::ExitCode::Io, "UnwritableImage", "cannot write (" + out->geterror() + ")"};
    return true;
}

}  // namespace verve::ibl
