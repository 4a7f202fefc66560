// --max-memory (memory_estimate.h): image headers read without decoding, hostile sizes refused
// before anything is decoded, and declared counts checked against real buffers before allocating.
#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/load/memory_estimate.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;

namespace {

// A PNG signature and IHDR claiming w x h (no image data: the header is all the estimate reads).
std::vector<std::uint8_t> png_header(std::uint32_t w, std::uint32_t h) {
    std::vector<std::uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
    for (std::uint32_t v : {w, h}) {
        for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
    }
    b.insert(b.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});
    return b;
}

// SOI, an APP0 segment, then SOF2 (progressive) with height h and width w.
std::vector<std::uint8_t> jpeg_header(std::uint16_t w, std::uint16_t h) {
    std::vector<std::uint8_t> b = {0xff, 0xd8, 0xff, 0xe0, 0, 6, 'J', 'F', 'I', 'F', 0xff, 0xc2, 0, 11, 8};
    b.insert(b.end(), {static_cast<std::uint8_t>(h >> 8), static_cast<std::uint8_t>(h),
                       static_cast<std::uint8_t>(w >> 8), static_cast<std::uint8_t>(w), 1, 1, 0x11, 0});
    return b;
}

std::optional<Document> load_with(const nlohmann::json& j, const Options& options, verve::diag::Reporter& r) {
    const std::string text = j.dump();
    return load_from_memory(std::vector<std::uint8_t>(text.begin(), text.end()), "m.gltf", ".", options, r);
}

bool has_code(const verve::diag::Reporter& r, const std::string& code) {
    for (const auto& d : r.diagnostics()) {
        UNSCOPED_INFO(verve::diag::format(d));
        if (d.code == code) return true;
    }
    return false;
}

}  // namespace

TEST_CASE("memory: image dimensions come from the PNG or JPEG header", "[memory]") {
    const auto one = image_dimensions(test::png_bytes());
    REQUIRE(one);
    CHECK(*one == std::make_pair(1u, 1u));
    CHECK(image_dimensions(png_header(65536, 3)) == std::make_pair(65536u, 3u));
    CHECK(image_dimensions(jpeg_header(640, 480)) == std::make_pair(640u, 480u));
    CHECK_FALSE(image_dimensions(std::vector<std::uint8_t>{0xff, 0xd8, 0xff}));
    CHECK_FALSE(image_dimensions(std::vector<std::uint8_t>{'G', 'I', 'F', '8', '9', 'a'}));
}

TEST_CASE("memory: a tiny file claiming a 65536 x 65536 texture is refused before decoding", "[memory]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    j["textures"] = {{{"source", 0}}};
    j["images"] = {{{"uri", "data:image/png;base64," + test::base64(png_header(65536, 65536))}}};
    verve::diag::Reporter r;
    CHECK_FALSE(load_with(j, Options{}, r));  // 65536^2 x 64 bytes is far over the default 8 GiB
    CHECK(has_code(r, "MemoryLimit"));
}

TEST_CASE("memory: huge accessor counts are refused by the estimate, or before allocating", "[memory]") {
    auto j = test::quad_document();
    for (int a = 0; a < 3; ++a) {
        j["accessors"][a].erase("bufferView");   // zeros, which the reader would allocate...
        j["accessors"][a]["count"] = 200000000;  // ...for 200M vertices
    }
    verve::diag::Reporter r;
    CHECK_FALSE(load_with(j, Options{}, r));
    CHECK(has_code(r, "MemoryLimit"));

    // With no memory limit, a count over the view it reads from is caught by the bounds check
    // (count x stride against the buffer view) before the accessor is allocated: by the
    // validation pass, or at the latest by the accessor reader.
    auto k = test::quad_document();
    for (int a = 0; a < 3; ++a) k["accessors"][a]["count"] = 100000000;
    Options unlimited;
    unlimited.max_memory = 0;
    verve::diag::Reporter r2;
    const auto doc = load_with(k, unlimited, r2);
    if (doc) CHECK_FALSE(compile(*doc, unlimited, r2));
    CHECK(has_code(r2, "ACCESSOR_TOO_LONG"));
}

TEST_CASE("memory: the limit applies before loading and scales with the asset", "[memory]") {
    const auto j = test::quad_document();
    Options tiny;
    tiny.max_memory = 100;  // less than the file itself
    verve::diag::Reporter r;
    CHECK_FALSE(load_with(j, tiny, r));
    CHECK(has_code(r, "MemoryLimit"));

    Options roomy;
    roomy.max_memory = 1 << 20;
    verve::diag::Reporter r2;
    const auto doc = load_with(j, roomy, r2);
    REQUIRE(doc);
    const MemoryEstimate e = estimate_memory(*doc, j.dump().size());
    CHECK(e.loaded >= doc->model.buffers[0].data.size());
    CHECK(e.geometry >= 4 * 72);  // at least one copy of every vertex's streams
    CHECK(e.total() < roomy.max_memory);
}
