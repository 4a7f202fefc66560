// The C interface of the OpenImageIO image module (image_module_oiio.cpp), which textures.cpp
// loads with dlopen the first time an image is decoded. OpenImageIO's dependency closure (about
// 260 shared libraries: codecs, OpenCV, ffmpeg) costs ~130 MB of resident memory and a large
// share of start-up time, so a compile without textures never pays for it.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" {

struct VerveDecodedImage {
    std::uint32_t width;
    std::uint32_t height;
    float* rgba;  // width * height * 4 straight-alpha values, rows top first; free with the module's free
};

// Decodes PNG or JPEG bytes (`is_png` selects the plugin). Returns 0 on success; otherwise writes
// a NUL-terminated message of at most `error_size` bytes to `error`.
using VerveDecodeImageFn = int (*)(const std::uint8_t* bytes, std::size_t size, int is_png, VerveDecodedImage* out,
                                   char* error, std::size_t error_size);
using VerveFreeImageFn = void (*)(VerveDecodedImage* image);

inline constexpr const char* kVerveDecodeImageSymbol = "verve_gl_asset_gen_decode_image";
inline constexpr const char* kVerveFreeImageSymbol = "verve_gl_asset_gen_free_image";
inline constexpr const char* kVerveImageModuleName = "libverve_gl_asset_gen_oiio.so";
}
