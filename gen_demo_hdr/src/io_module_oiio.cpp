// The image/colour I/O module: OpenImageIO reading and writing, OpenColorIO conversion, behind
// the C interface of io_module.h (loaded with dlopen by load.cpp and colorspace.cpp).
#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io_module.h"

namespace OCIO = OCIO_NAMESPACE;

namespace {

void set_error(char* error, std::size_t size, const std::string& text) {
    if (size == 0) return;
    std::snprintf(error, size, "%s", text.c_str());
}

void copy_text(char* dst, std::size_t size, const std::string& text) {
    std::snprintf(dst, size, "%s", text.c_str());
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) int verve_gen_demo_hdr_load_into(const char* path, VerveIblImage* out,
                                                                        VerveIblAllocFn alloc, void* alloc_context,
                                                                        char* error, std::size_t error_size) {
    std::memset(out, 0, sizeof *out);
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        set_error(error, error_size, "cannot open the image (" + OIIO::geterror() + ")");
        return 1;
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth != 1) {
        set_error(error, error_size, "the image has no pixels");
        return 3;
    }
    const int nch = spec.nchannels;
    // R, G, B by name where the file names them, else the first three; grey for 1-2 channels.
    int idx[3] = {0, std::min(1, nch - 1), std::min(2, nch - 1)};
    if (nch < 3) idx[1] = idx[2] = 0;
    for (int c = 0; c < nch; ++c) {
        const std::string& name = spec.channelnames[std::size_t(c)];
        if (name == "R" || name == "r") idx[0] = c;
        if (name == "G" || name == "g") idx[1] = c;
        if (name == "B" || name == "b") idx[2] = c;
    }
    const std::size_t texels = std::size_t(spec.width) * std::size_t(spec.height);
    float* rgb = alloc(alloc_context, std::uint32_t(spec.width), std::uint32_t(spec.height));
    if (rgb == nullptr) {
        set_error(error, error_size, "out of memory");
        return 2;
    }
    if (nch >= 3 && idx[0] == 0 && idx[1] == 1 && idx[2] == 2) {
        // R, G, B are the first three channels (OpenImageIO's order for RGB and RGBA files):
        // decoded straight into the destination.
        if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, rgb)) {
            set_error(error, error_size, "cannot decode the pixels (" + in->geterror() + ")");
            return 2;
        }
    } else {
        std::vector<float> pixels(texels * std::size_t(nch));
        if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, pixels.data())) {
            set_error(error, error_size, "cannot decode the pixels (" + in->geterror() + ")");
            return 2;
        }
        for (std::size_t i = 0; i < texels; ++i)
            for (int c = 0; c < 3; ++c)
                rgb[i * 3 + std::size_t(c)] = pixels[i * std::size_t(nch) + std::size_t(idx[c])];
    }
    out->width = std::uint32_t(spec.width);
    out->height = std::uint32_t(spec.height);
    copy_text(out->format, sizeof out->format, in->format_name());
    copy_text(out->compression, sizeof out->compression, spec.get_string_attribute("compression"));
    copy_text(out->colorspace, sizeof out->colorspace, spec.get_string_attribute("oiio:ColorSpace"));
    if (const OIIO::ParamValue* p = spec.find_attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8))) {
        out->has_chromaticities = 1;
        std::memcpy(out->chromaticities, p->data(), 8 * sizeof(float));
    }
    in->close();
    return 0;
}

__attribute__((visibility("default"))) int verve_gen_demo_hdr_save(const char* path, const float* rgb,
                                                                   std::uint32_t width, std::uint32_t height,
                                                                   char* error, std::size_t error_size) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        set_error(error, error_size, "no writer for this file type");
        return 1;
    }
    OIIO::ImageSpec spec(int(width), int(height), 3, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", "zip");
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb) || !out->close()) {
        set_error(error, error_size, "cannot write (" + out->geterror() + ")");
        return 1;
    }
    return 0;
}

__attribute__((visibility("default"))) int verve_gen_demo_hdr_convert(float* rgb, std::uint32_t width,
                                                                      std::uint32_t height, const double* m,
                                                                      int srgb_decode, char* error,
                                                                      std::size_t error_size) {
    try {
        OCIO::GroupTransformRcPtr group = OCIO::GroupTransform::Create();
        if (srgb_decode) {
            // IEC 61966-2-1: ((v + 0.055) / 1.055)^2.4 above the linear segment (forward = decode).
            OCIO::ExponentWithLinearTransformRcPtr eotf = OCIO::ExponentWithLinearTransform::Create();
            eotf->setGamma({2.4, 2.4, 2.4, 1.0});
            eotf->setOffset({0.055, 0.055, 0.055, 0.0});
            group->appendTransform(eotf);
        }
        OCIO::MatrixTransformRcPtr mt = OCIO::MatrixTransform::Create();
        const double m44[16] = {m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, 0, 0, 0, 1};
        mt->setMatrix(m44);
        group->appendTransform(mt);
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateRaw();
        OCIO::ConstProcessorRcPtr proc = config->getProcessor(group);
        OCIO::ConstCPUProcessorRcPtr cpu =
            proc->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_F32, OCIO::BIT_DEPTH_F32, OCIO::OPTIMIZATION_DEFAULT);
        OCIO::PackedImageDesc desc(rgb, long(width), long(height), 3);
        cpu->apply(desc);
    } catch (const OCIO::Exception& e) {
        set_error(error, error_size, std::string("OpenColorIO: ") + e.what());
        return 1;
    }
    return 0;
}
}
