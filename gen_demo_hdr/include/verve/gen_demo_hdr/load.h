// Reading environment images: Radiance .hdr in the standard layout through our own decoder
// (rgbe.h), OpenEXR with R, G, B (or one grey channel) through OpenEXR itself (exr.h: scanline or
// tiled, half or float, any compression OpenEXR decodes, DWAA/DWAB included), everything else
// through OpenImageIO: the files those two decline and anything else OpenImageIO reads. The first three channels (R, G,
// B when named so) are read as float; a one- or two-channel image is grey (channel 0 replicated); alpha and other
// channels are ignored. OpenImageIO lives in a module loaded with dlopen on first use (src/io_module.h says why); a
// missing module is an Internal error.
#pragma once

#include <filesystem>
#include <string>

#include "verve/gen_demo_hdr/colorspace.h"
#include "verve/gen_demo_hdr/image.h"
#include "verve/gen_demo_hdr/result.h"

namespace verve::ibl {

struct LoadedImage {
    Image image;                               // as stored: not yet sanitised nor converted
    std::string format;                        // OpenImageIO's format name ("hdr", "openexr", ...)
    std::string compression;                   // as the file declares it ("" when none)
    std::optional<ColorSpace> metadata_space;  // from the file's metadata, when it says
};

// Reads the whole first subimage. Error messages do not repeat the path (diagnostics add it).
// Errors: Io (cannot open or read), InvalidInput (no pixels, zero size, or an OpenEXR file exr.h
// refuses: its codes and the byte offset at fault).
Result<LoadedImage> load_image(const std::filesystem::path& path);

// load_image without the RGBE and OpenEXR readers: always through OpenImageIO (their test oracle).
Result<LoadedImage> load_image_openimageio(const std::filesystem::path& path);

// Writes an RGB float image (OpenEXR when the extension is .exr, else whatever OpenImageIO infers).
Result<bool> save_image(const std::filesystem::path& path, const Image& image);

}  // namespace verve::ibl
