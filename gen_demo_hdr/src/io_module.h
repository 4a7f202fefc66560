// The C interface of the image/colour I/O module (io_module_oiio.cpp), which load.cpp and
// colorspace.cpp load with dlopen the first time an image is read or written or a colour space
// converted. OpenImageIO's dependency closure (about 260 shared libraries) costs ~0.3 s of
// start-up and ~130 MB of memory: the built-in studio and every already-linear input never pay
// for it at start-up (the pattern of gl_asset_gen's image module).
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" {

// Where the module decodes to: the caller's buffer of width * height * 3 floats, or null (the
// module then fails with 2). The module reads straight into it: an 8k float equirect is 400 MB, and
// a module-owned copy cost two more buffers of that size and their page faults.
using VerveIblAllocFn = float* (*)(void* context, std::uint32_t width, std::uint32_t height);

struct VerveIblImage {
    std::uint32_t width;
    std::uint32_t height;
    char format[32];         // OpenImageIO's format name
    char compression[64];    // as the file declares it
    int has_chromaticities;  // the file carries an OpenEXR chromaticities attribute
    float chromaticities[8];
    char colorspace[64];  // oiio:ColorSpace, "" when absent
};

// Returns 0 on success; 1: cannot open (I/O), 2: cannot decode (I/O), 3: no pixels (invalid).
// Otherwise writes a NUL-terminated message of at most `error_size` bytes to `error`.
// The pixels (rows top first) go to alloc(alloc_context, width, height).
using VerveIblLoadFn = int (*)(const char* path, VerveIblImage* out, VerveIblAllocFn alloc, void* alloc_context,
                               char* error, std::size_t error_size);
// Writes RGB floats (OpenEXR for .exr, else by extension). 0 on success.
using VerveIblSaveFn = int (*)(const char* path, const float* rgb, std::uint32_t width, std::uint32_t height,
                               char* error, std::size_t error_size);
// Applies, in place through an OpenColorIO CPU processor, the sRGB decoding (when `srgb_decode`)
// then the row-major 3x3 matrix `m`. 0 on success.
using VerveIblConvertFn = int (*)(float* rgb, std::uint32_t width, std::uint32_t height, const double* m,
                                  int srgb_decode, char* error, std::size_t error_size);

// A new name for a new signature: a stale module is refused ("lacks the I/O symbols"), not misused.
inline constexpr const char* kVerveIblLoadSymbol = "verve_gen_demo_hdr_load_into";
inline constexpr const char* kVerveIblSaveSymbol = "verve_gen_demo_hdr_save";
inline constexpr const char* kVerveIblConvertSymbol = "verve_gen_demo_hdr_convert";
inline constexpr const char* kVerveIblModuleName = "libverve_gen_demo_hdr_io.so";
}
