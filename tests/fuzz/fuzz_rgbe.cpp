// libFuzzer target of gen_demo_hdr's RGBE (.hdr) reader (rgbe.h). Properties checked on every
// input:
//  - decode_rgbe never crashes, hangs or reads outside the input (ASan/UBSan);
//  - what it accepts is an image of the declared size, within its texel limit, every channel
//    finite and in [0, 255 * 2^119] (an 8-bit mantissa times 2^(E - 136), E <= 255);
//  - decoding is a function of the bytes: the same input decodes to the same floats again.
// Seeds: tests/fuzz/rgbe_seeds (flat, run-length and mixed scanlines).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "verve/gen_demo_hdr/rgbe.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    const auto image = verve::ibl::decode_rgbe(bytes);
    if (!image) return 0;
    const std::uint64_t texels = std::uint64_t(image->width) * image->height;
    if (image->width == 0 || image->height == 0 || texels > (std::uint64_t(1) << 27) || image->rgb.size() != texels * 3)
        std::abort();
    const float largest = std::ldexp(255.0f, 119);
    for (const float v : image->rgb)
        if (!std::isfinite(v) || v < 0.0f || v > largest) std::abort();
    const auto again = verve::ibl::decode_rgbe(bytes);
    if (!again || again->width != image->width || again->height != image->height || again->rgb != image->rgb)
        std::abort();
    return 0;
}
