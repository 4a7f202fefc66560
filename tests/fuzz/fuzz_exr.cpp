// libFuzzer target of gen_demo_hdr's OpenEXR reader (exr.h) and its layout checks (exr_layout.h).
// Properties checked on every input:
//  - decode_exr never crashes, hangs or reads outside the input (ASan/UBSan), and never allocates
//    more than the layout checks allow (scripts/fuzz runs it with -rss_limit_mb=2048, which is
//    also libFuzzer's limit on one allocation: a 2^28-texel image is refused below ~1.5 GiB
//    only when the input could hold it, which no fuzzed input of a few kilobytes can);
//  - a refusal is InvalidInput with a code from exr_layout.h's list or BadExrData, and a byte
//    offset inside the input;
//  - an accepted image has a size within 2^28 texels and 3 floats a texel;
//  - decoding is a function of the bytes, whatever the thread count: one thread and three threads
//    give the same floats (bit for bit) and the same refusal.
// Seeds: small files of every compression, scanline and tiled, written with OpenEXR by
// write_exr_seeds (scripts/fuzz).
#include <tbb/task_arena.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>
#include <span>
#include <string>

#include "verve/gen_demo_hdr/exr.h"

namespace {

using Decoded = verve::ibl::Result<std::optional<verve::ibl::LoadedImage>>;

Decoded decode_with_threads(std::span<const std::uint8_t> bytes, int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return verve::ibl::decode_exr(bytes, "fuzz.exr"); });
}

bool same(const Decoded& a, const Decoded& b) {
    if (a.ok() != b.ok()) return false;
    if (!a.ok()) return a.error().code == b.error().code && a.error().offset == b.error().offset;
    if (a->has_value() != b->has_value()) return false;
    if (!a->has_value()) return true;
    const auto& x = (*a)->image;
    const auto& y = (*b)->image;
    return x.width == y.width && x.height == y.height && x.rgb.size() == y.rgb.size() &&
           std::memcmp(x.rgb.data(), y.rgb.data(), x.rgb.size() * sizeof(float)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::set<std::string> codes = {"BadExrHeader", "ExrTooLarge",  "BadExrChunkCount", "BadExrOffsets",
                                                "BadExrChunk",  "TruncatedExr", "BadExrData"};
    const std::span<const std::uint8_t> bytes(data, size);
    const Decoded one = decode_with_threads(bytes, 1);
    if (!one.ok()) {
        const auto& e = one.error();
        if (e.exit != verve::diag::ExitCode::InvalidInput || !codes.count(e.code) || !e.offset || *e.offset > size)
            std::abort();
    } else if (one->has_value()) {
        const auto& im = (*one)->image;
        const std::uint64_t texels = std::uint64_t(im.width) * im.height;
        if (im.width == 0 || im.height == 0 || texels > (std::uint64_t(1) << 28) || im.rgb.size() != texels * 3)
            std::abort();
    }
    if (!same(one, decode_with_threads(bytes, 3))) std::abort();
    return 0;
}
