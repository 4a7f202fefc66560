// The OpenImageIO image module (see image_module.h): built as a MODULE library, loaded on demand.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "image_module.h"

namespace {

int fail(char* error, std::size_t size, const std::string& message) {
    if (size > 0) {
        const std::size_t n = std::min(size - 1, message.size());
        std::memcpy(error, message.data(), n);
        error[n] = '\0';
    }
    return 1;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int verve_gl_asset_gen_decode_image(const std::uint8_t* bytes,
                                                                                      std::size_t size, int is_png,
                                                                                      VerveDecodedImage* out,
                                                                                      char* error,
                                                                                      std::size_t error_size) {
    try {
        OIIO::Filesystem::IOMemReader reader(bytes, size);
        // glTF colours are straight (unassociated) alpha: ask OpenImageIO not to premultiply. With a
        // configuration, OpenImageIO takes the I/O proxy from it.
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        OIIO::Filesystem::IOProxy* proxy = &reader;
        config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        auto in = OIIO::ImageInput::open(is_png ? "image.png" : "image.jpg", &config, &reader);
        if (!in) return fail(error, error_size, "OpenImageIO cannot open the image: " + OIIO::geterror());
        const OIIO::ImageSpec& spec = in->spec();
        if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.width > 65536 || spec.height > 65536) {
            return fail(error, error_size, "the image has an invalid size");
        }
        const auto w = static_cast<std::uint32_t>(spec.width), h = static_cast<std::uint32_t>(spec.height);
        const int nch = std::min(spec.nchannels, 4);
        std::vector<float> raw(std::size_t{w} * h * static_cast<std::size_t>(nch));
        if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, raw.data())) {
            return fail(error, error_size, "OpenImageIO cannot decode the image: " + in->geterror());
        }
        auto* rgba = static_cast<float*>(std::malloc(std::size_t{w} * h * 4 * sizeof(float)));
        if (rgba == nullptr) return fail(error, error_size, "out of memory");
        for (std::size_t p = 0; p < std::size_t{w} * h; ++p) {
            const float* s = &raw[p * static_cast<std::size_t>(nch)];
            float* d = &rgba[p * 4];
            switch (nch) {
                case 1:
                    d[0] = d[1] = d[2] = s[0];
                    d[3] = 1;
                    break;
                case 2:
                    d[0] = d[1] = d[2] = s[0];
                    d[3] = s[1];
                    break;
                case 3:
                    d[0] = s[0];
                    d[1] = s[1];
                    d[2] = s[2];
                    d[3] = 1;
                    break;
                default:
                    d[0] = s[0];
                    d[1] = s[1];
                    d[2] = s[2];
                    d[3] = s[3];
                    break;
            }
        }
        out->width = w;
        out->height = h;
        out->rgba = rgba;
        return 0;
    } catch (const std::exception& e) {  // nothing may cross the C boundary
        return fail(error, error_size, std::string("OpenImageIO failed: ") + e.what());
    }
}

extern "C" __attribute__((visibility("default"))) void verve_gl_asset_gen_free_image(VerveDecodedImage* image) {
    std::free(image->rgba);
    image->rgba = nullptr;
}
