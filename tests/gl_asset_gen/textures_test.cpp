#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/textures/textures.h"

using namespace verve::gl_asset_gen;

namespace {

Image two_texels(std::array<float, 4> a, std::array<float, 4> b) {
    Image img;
    img.width = 2;
    img.height = 1;
    img.rgba = {a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]};
    return img;
}

// A width x height image of one value in every channel.
Image uniform_image(std::uint32_t width, std::uint32_t height, float value) {
    Image img;
    img.width = width;
    img.height = height;
    img.rgba.assign(std::size_t(width) * height * 4, value);
    return img;
}

}  // namespace

TEST_CASE("mip chains go down to 1x1 with the vmesh sizes", "[textures]") {
    const auto t = build_texture(uniform_image(5, 3, 0.5f), ColorRole::Linear, 0);
    REQUIRE(t.mips.size() == 3);  // 5x3, 2x1, 1x1
    CHECK(t.mips[0].size() == 5 * 3 * 4);
    CHECK(t.mips[1].size() == 2 * 1 * 4);
    CHECK(t.mips[2].size() == 4);
    for (const auto& m : t.mips) {
        for (auto v : m) CHECK(v == 128);  // a constant image stays constant at every level
    }
}

TEST_CASE("sRGB textures are filtered in linear light", "[textures]") {
    const auto t = build_texture(two_texels({0, 0, 0, 0}, {1, 1, 1, 1}), ColorRole::Srgb, 0);
    CHECK(t.srgb);
    REQUIRE(t.mips.size() == 2);
    // Linear average 0.5 encodes to sRGB 0.7354 -> 188 (a gamma-space average would give 128).
    CHECK(int{t.mips[1][0]} == 188);
    CHECK(int{t.mips[1][3]} == 128);  // alpha is linear
    // Level 0 keeps the source texels exactly.
    CHECK(t.mips[0] == std::vector<std::uint8_t>{0, 0, 0, 0, 255, 255, 255, 255});
}

TEST_CASE("normal-map mips are renormalised", "[textures]") {
    // +X and +Z encoded as (n + 1) / 2.
    const auto t = build_texture(two_texels({1, 0.5f, 0.5f, 1}, {0.5f, 0.5f, 1, 1}), ColorRole::Normal, 0);
    REQUIRE(t.mips.size() == 2);
    CHECK_FALSE(t.srgb);
    // Average (0.5, 0, 0.5) renormalised to (0.7071, 0, 0.7071) -> 0.8536 -> 218.
    CHECK(int{t.mips[1][0]} == 218);
    CHECK(int{t.mips[1][1]} == 128);
    CHECK(int{t.mips[1][2]} == 218);
}

TEST_CASE("textures larger than the maximum size are downscaled, aspect ratio kept", "[textures]") {
    const auto t = build_texture(uniform_image(64, 16, 1.0f), ColorRole::Linear, 16);
    CHECK(t.width == 16);
    CHECK(t.height == 4);
    CHECK(t.mips.size() == 5);  // 16x4, 8x2, 4x1, 2x1, 1x1
}

TEST_CASE("8-bit PNG decoding without OpenImageIO, other formats are refused", "[textures]") {
    const auto bytes = test::png_bytes();
    auto img = decode_image(bytes, "t.gltf", "/images/0");
    REQUIRE(img);
    CHECK(img->width == 1);
    REQUIRE(img->rgba8.size() == 4);  // 8 bits: decoded directly, as stored
    CHECK(int{img->rgba8[0]} == 255);
    CHECK(int{img->rgba8[1]} == 0);
    CHECK(int{img->rgba8[3]} == 127);
    auto bad = decode_image({'G', 'I', 'F', '8', '9', 'a'}, "t.gltf", "/images/3");
    REQUIRE_FALSE(bad);
    CHECK(bad.error().code == "UnsupportedImage");
    CHECK(bad.error().pointer == "/images/3");
}
