// Environment images in and out through the OpenImageIO module (see load.h, io_module.h).
#include "verve/gen_demo_hdr/load.h"

#include <exception>
#include <new>

#include "io_loader.h"
#include "verve/gen_demo_hdr/exr.h"
#include "verve/gen_demo_hdr/rgbe.h"

namespace verve::ibl {

Result<LoadedImage> load_image(const std::filesystem::path& path) {
    // Radiance .hdr in the standard layout: our own decoder, no OpenImageIO start-up (rgbe.h).
    // Linear Rec.709 (no colour metadata), as OpenImageIO reports it.
    if (std::optional<Image> rgbe = read_rgbe(path)) {
        LoadedImage out;
        out.image = std::move(*rgbe);
        out.format = "hdr";
        return out;
    }
    // OpenEXR through OpenEXR itself: no OpenImageIO start-up either (exr.h). A refused file is
    // not handed on: OpenImageIO would allocate whatever its header claims.
    Result<std::optional<LoadedImage>> exr = read_exr(path);
    if (!exr) return exr.error();
    if (*exr) return std::move(**exr);
    return load_image_openimageio(path);
}

Result<LoadedImage> load_image_openimageio(const std::filesystem::path& path) {
    const IoModule& io = io_module();
    if (!io.load) return Error{diag::ExitCode::Internal, "MissingModule", io.error};
    VerveIblImage img;
    char error[512] = {0};
    LoadedImage out;
    // The module decodes into the Image's own buffer (io_module.h).
    const VerveIblAllocFn alloc = [](void* context, std::uint32_t w, std::uint32_t h) -> float* {
        Image& image = *static_cast<Image*>(context);
        // Any exception stops here: it must not unwind through the module's C interface (a hostile
        // header's w x h x 3 over vector::max_size() throws length_error, not bad_alloc).
        try {
            image = Image(w, h);
        } catch (const std::exception&) {
            return nullptr;
        }
        return image.rgb.data();
    };
    const int rc = io.load(path.c_str(), &img, alloc, &out.image, error, sizeof error);
    if (rc != 0)
        return Error{rc == 3 ? diag::ExitCode::InvalidInput : diag::ExitCode::Io,
                     rc == 3 ? "EmptyImage" : "UnreadableImage", error};
    out.format = img.format;
    out.compression = img.compression;
    if (img.has_chromaticities) {
        Chromaticities c;
        for (int i = 0; i < 8; ++i) c[std::size_t(i)] = img.chromaticities[i];
        out.metadata_space = ColorSpace{"exr_chromaticities", c, false};
    } else if (auto named = color_space_by_name(img.colorspace)) {
        out.metadata_space = named;
    }
    return out;
}

Result<bool> save_image(const std::filesystem::path& path, const Image& image) {
    const IoModule& io = io_module();
    if (!io.save) return Error{diag::ExitCode::Internal, "MissingModule", io.error};
    char error[512] = {0};
    if (io.save(path.c_str(), image.rgb.data(), image.width, image.height, error, sizeof error) != 0)
        return Error{diag::ExitCode::Io, "UnwritableImage", error};
    return true;
}

}  // namespace verve::ibl
