// Texture encodings chosen by gl_asset_gen (texture_encode.h): budgets, extreme sizes, alpha.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_gltf.h"
#include "verve/formats/texture_codec.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/textures/texture_encode.h"

using namespace verve;
using namespace verve::gl_asset_gen;

namespace {

std::vector<std::uint8_t> smooth(std::uint32_t w, std::uint32_t h, int alpha) {
    std::vector<std::uint8_t> out(std::size_t{w} * h * 4);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            std::uint8_t* p = &out[(std::size_t{y} * w + x) * 4];
            p[0] = static_cast<std::uint8_t>(128 + 90 * std::sin(0.11 * x));
            p[1] = static_cast<std::uint8_t>(128 + 90 * std::cos(0.07 * y));
            p[2] = static_cast<std::uint8_t>((x + y) & 0xff);
            p[3] = alpha == 0   ? 255
                   : alpha == 1 ? ((x / 8 + y / 8) % 2 ? 255 : 0)
                                : static_cast<std::uint8_t>(x & 0xff);
        }
    return out;
}

// A normal map of random directions on the upper hemisphere: no lossy coding keeps it in budget.
std::vector<std::uint8_t> noisy_normals(std::uint32_t w, std::uint32_t h) {
    std::vector<std::uint8_t> out(std::size_t{w} * h * 4);
    std::uint32_t s = 12345;
    for (std::size_t i = 0; i < out.size(); i += 4) {
        s = s * 1664525u + 1013904223u;
        const double a = (s >> 8) * (6.283185307 / 16777216.0);
        s = s * 1664525u + 1013904223u;
        const double z = 0.2 + 0.8 * ((s >> 8) / 16777216.0), r = std::sqrt(1 - z * z);
        out[i] = static_cast<std::uint8_t>(std::lround((r * std::cos(a) * 0.5 + 0.5) * 255));
        out[i + 1] = static_cast<std::uint8_t>(std::lround((r * std::sin(a) * 0.5 + 0.5) * 255));
        out[i + 2] = static_cast<std::uint8_t>(std::lround((z * 0.5 + 0.5) * 255));
        out[i + 3] = 255;
    }
    return out;
}

vmesh::Texture encode(const std::vector<std::uint8_t>& level0, std::uint32_t w, std::uint32_t h, ColorRole role,
                      TextureReport& report, TextureCodec codec = TextureCodec::Webp) {
    Options options;
    options.texture_codec = codec;
    auto t = encode_texture(level0, w, h, role, options, report);
    REQUIRE(t);
    return std::move(*t);
}

std::vector<std::uint8_t> decoded(const vmesh::Texture& t) {
    auto d = vmesh::decode_level(
        t.encoding == vmesh::TextureEncoding::Png ? vmesh::ImageFormat::Png : vmesh::ImageFormat::Webp, t.stored[0],
        t.width, t.height);
    REQUIRE(d);
    return std::move(*d);
}

}  // namespace

TEST_CASE("colour maps are lossy WebP, level 0 stored and the full chain regenerated", "[textures]") {
    const auto level0 = smooth(64, 32, 0);
    TextureReport report;
    const auto t = encode(level0, 64, 32, ColorRole::Srgb, report);
    CHECK(t.encoding == vmesh::TextureEncoding::Webp);
    CHECK(t.stored.size() == 1);
    CHECK(t.level_count == 7);  // 64x32 .. 1x1
    CHECK(t.srgb);
    CHECK(rgba8_error(decoded(t), level0).psnr > 30.0);
}

TEST_CASE("data maps take the lowest quality within their budget, else lossless", "[textures]") {
    // A smooth normal map fits the angular budget lossy.
    std::vector<std::uint8_t> flat(64 * 64 * 4);
    for (std::size_t i = 0; i < flat.size(); i += 4) {
        flat[i] = static_cast<std::uint8_t>(128 + (i / 4 % 64) / 4);
        flat[i + 1] = 128;
        flat[i + 2] = 250;
        flat[i + 3] = 255;
    }
    TextureReport smooth_report;
    const auto s = encode(flat, 64, 64, ColorRole::Normal, smooth_report);
    CHECK(normal_rms_degrees(decoded(s), flat) <= kNormalBudgetDegrees);
    CHECK(s.unit_vectors);
    // Noise does not: it is stored losslessly, exactly, and the report says why.
    const auto noise = noisy_normals(300, 300);  // over kTryBothTexels: lossless only for the budget
    TextureReport noise_report;
    const auto n = encode(noise, 300, 300, ColorRole::Normal, noise_report);
    CHECK(noise_report.encoding == "webp-lossless");
    CHECK(noise_report.lossy_error > kNormalBudgetDegrees);
    CHECK(decoded(n) == noise);
}

TEST_CASE("extreme sizes: 1x1 and a 16384-texel edge", "[textures]") {
    const std::vector<std::uint8_t> one{10, 20, 30, 255};
    TextureReport r1;
    const auto t1 = encode(one, 1, 1, ColorRole::Srgb, r1);
    CHECK(t1.level_count == 1);
    CHECK(r1.encoding == "webp-lossless");  // small images try both; lossless wins at 1 texel
    CHECK(decoded(t1) == one);
    // Over WebP's 16383: PNG, exact. (16384 x 2 keeps the test cheap; the code path is the edge.)
    const auto wide = smooth(16384, 2, 0);
    TextureReport r2;
    const auto t2 = encode(wide, 16384, 2, ColorRole::Srgb, r2);
    CHECK(t2.encoding == vmesh::TextureEncoding::Png);
    CHECK(t2.level_count == 15);
    CHECK(decoded(t2) == wide);
}

TEST_CASE("alpha survives lossy colour coding exactly, masked and blended", "[textures]") {
    for (int alpha : {1, 2}) {
        const auto level0 = smooth(128, 64, alpha);
        TextureReport report;
        const auto t = encode(level0, 128, 64, ColorRole::Srgb, report);
        CHECK(report.encoding == "webp-lossy");
        const auto back = decoded(t);
        const auto e = rgba8_error(back, level0);
        CHECK(e.psnr > 30.0);
        bool alpha_exact = true;
        for (std::size_t i = 3; i < back.size(); i += 4) alpha_exact = alpha_exact && back[i] == level0[i];
        CHECK(alpha_exact);
    }
}

TEST_CASE("measured levels: the regenerated chain is close to the raw baked one", "[textures]") {
    Image image;
    image.width = 64;
    image.height = 64;
    image.rgba8 = smooth(64, 64, 0);
    const auto raw = build_texture(image, ColorRole::Srgb, 0);
    TextureReport report;
    auto t = encode(raw.mips[0], 64, 64, ColorRole::Srgb, report, TextureCodec::Png);
    measure_levels(t, raw, report);
    REQUIRE(report.errors.size() == raw.mips.size());
    CHECK(std::isinf(report.errors[0].psnr));                     // PNG: level 0 exact
    CHECK(report.errors[1].max_error == 0);                       // level 1 from the same 8-bit texels: identical
    for (const auto& e : report.errors) CHECK(e.max_error <= 2);  // deeper: 8-bit chain vs float chain
}

TEST_CASE("EXT_texture_webp sources are read: required extension accepted, WebP decoded", "[textures]") {
    // A 4x4 lossless WebP image in a second buffer, sampled only through EXT_texture_webp.
    const auto texels = smooth(4, 4, 2);
    vmesh::WebpSettings lossless;
    lossless.lossless = true;
    auto webp = vmesh::encode_webp(texels, 4, 4, lossless);
    REQUIRE(webp);
    nlohmann::json j = test::quad_document({}, 0);
    j["buffers"].push_back(
        {{"byteLength", webp->size()}, {"uri", "data:application/octet-stream;base64," + test::base64(*webp)}});
    j["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", webp->size()}});
    j["images"] = {{{"bufferView", 4}, {"mimeType", "image/webp"}}};
    j["textures"] = {{{"extensions", {{"EXT_texture_webp", {{"source", 0}}}}}}};
    j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    j["extensionsUsed"] = {"EXT_texture_webp"};
    j["extensionsRequired"] = {"EXT_texture_webp"};
    diag::Reporter reporter;
    auto doc = test::load_json(j, reporter);
    REQUIRE(doc);
    Options options;
    options.texture_codec = TextureCodec::Png;  // lossless: the stored level is the source exactly
    auto compiled = compile(*doc, options, reporter);
    INFO((reporter.diagnostics().empty() ? std::string() : reporter.diagnostics().front().message));
    REQUIRE(compiled);
    REQUIRE(compiled->mesh.textures.size() == 1);
    CHECK(decoded(compiled->mesh.textures[0]) == texels);
}
