// libFuzzer target of gl_asset_gen's decoding path (decompress.h): the fuzz input is a compressed
// stream wrapped in a small .glb whose JSON routes it through one decoder, then loaded and, when
// it decodes, compiled (so the decoded data meets the ordinary checks). Properties: no crash, no
// out-of-bounds access (ASan/UBSan), no unbounded allocation (libFuzzer's -rss_limit_mb), and
// every failure is an error diagnostic.
//
// Input: byte 0 picks the route (see kRoutes), bytes 1-2 the element count (little endian), the
// rest is the stream. write_decompress_seeds writes one valid input per route.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_decompress.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/output/compile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 3) return 0;
    const auto bytes = verve::fuzz::wrap_stream(data[0], static_cast<std::uint32_t>(data[1] | (data[2] << 8)),
                                                std::vector<std::uint8_t>(data + 3, data + size));
    verve::diag::Reporter reporter;
    auto doc = verve::gl_asset_gen::load_from_memory(bytes, "fuzz.glb", ".", reporter);
    if (!doc) {
        if (!reporter.has_errors()) std::abort();  // a failure must say why
        return 0;
    }
    verve::gl_asset_gen::Options options;
    options.optimize = false;
    auto compiled = verve::gl_asset_gen::compile(*doc, options, reporter);
    if (!compiled && !reporter.has_errors()) std::abort();
    return 0;
}
