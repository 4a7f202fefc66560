// The texture level encodings of .vmesh (PNG, WebP), the mip filter the reader regenerates levels
// with, and files that store them: against brute-force references and hostile bytes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <sys/resource.h>

#include "repair_checksums.h"
#include "samples.h"
#include "verve/formats/texture_codec.h"
#include "verve/formats/texture_mips.h"
#include "verve/formats/vmesh.h"

using namespace verve;
using namespace verve::vmesh;

namespace {

// Deterministic pseudo-random texels (xorshift), `alpha`: 0 opaque, 1 masked (0/255), 2 blended.
std::vector<std::uint8_t> noise(std::uint32_t w, std::uint32_t h, int alpha, std::uint32_t seed = 1) {
    std::vector<std::uint8_t> out(std::size_t{w} * h * 4);
    std::uint32_t x = seed * 2654435761u + 1;
    for (std::size_t i = 0; i < out.size(); ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        out[i] = static_cast<std::uint8_t>(x >> 24);
        if (i % 4 == 3) out[i] = alpha == 0 ? 255 : alpha == 1 ? (out[i] & 1 ? 255 : 0) : out[i];
    }
    return out;
}

// A smooth image (what lossy coding is meant for), with the same alpha choices as noise().
std::vector<std::uint8_t> gradient(std::uint32_t w, std::uint32_t h, int alpha) {
    std::vector<std::uint8_t> out(std::size_t{w} * h * 4);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            std::uint8_t* p = &out[(std::size_t{y} * w + x) * 4];
            p[0] = static_cast<std::uint8_t>(x * 255 / std::max(1u, w - 1));
            p[1] = static_cast<std::uint8_t>(y * 255 / std::max(1u, h - 1));
            p[2] = static_cast<std::uint8_t>(128 + 100 * std::sin(0.2 * (x + y)));
            p[3] = alpha == 0 ? 255 : alpha == 1 ? ((x / 4 + y / 4) % 2 ? 255 : 0) : static_cast<std::uint8_t>(x * 8);
        }
    return out;
}

double psnr_rgb(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (i % 4 != 3) sum += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    const double mse = sum / static_cast<double>(a.size() / 4 * 3);
    return mse == 0 ? 1e9 : 10 * std::log10(255.0 * 255.0 / mse);
}

bool alpha_equal(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    for (std::size_t i = 3; i < a.size(); i += 4)
        if (a[i] != b[i]) return false;
    return true;
}

}  // namespace

TEST_CASE("PNG levels round-trip exactly, RGB when opaque and RGBA otherwise", "[textures]") {
    for (int alpha : {0, 1, 2}) {
        for (auto [w, h] : {std::pair{1u, 1u}, std::pair{7u, 5u}, std::pair{64u, 3u}}) {
            const auto texels = noise(w, h, alpha, w * 31 + h);
            auto png = encode_png(texels, w, h);
            REQUIRE(png);
            bool opaque = true;
            for (std::size_t i = 3; i < texels.size(); i += 4) opaque = opaque && texels[i] == 255;
            CHECK(int{(*png)[25]} == (opaque ? 2 : 6));  // IHDR colour type
            auto back = decode_level(ImageFormat::Png, *png, w, h);
            REQUIRE(back);
            CHECK(*back == texels);
        }
    }
}

TEST_CASE("WebP: lossless is exact, lossy keeps alpha exactly and RGB close", "[textures]") {
    for (int alpha : {0, 1, 2}) {
        const auto texels = gradient(48, 40, alpha);
        WebpSettings lossless;
        lossless.lossless = true;
        auto exact = encode_webp(texels, 48, 40, lossless);
        REQUIRE(exact);
        auto back = decode_level(ImageFormat::Webp, *exact, 48, 40);
        REQUIRE(back);
        CHECK(*back == texels);
        auto lossy = encode_webp(texels, 48, 40, {});
        REQUIRE(lossy);
        back = decode_level(ImageFormat::Webp, *lossy, 48, 40);
        REQUIRE(back);
        CHECK(alpha_equal(*back, texels));  // masked cut-offs and blended coverage intact
        CHECK(psnr_rgb(*back, texels) > 30.0);
    }
    // 1x1, the smallest level of every chain.
    const std::vector<std::uint8_t> one{200, 100, 50, 255};
    auto file = encode_webp(one, 1, 1, {});
    REQUIRE(file);
    auto back = decode_level(ImageFormat::Webp, *file, 1, 1);
    REQUIRE(back);
    CHECK(std::abs(int{(*back)[0]} - 200) <= 8);
    CHECK(int{(*back)[3]} == 255);
    // WebP's 14-bit dimensions: a 16384-texel edge is refused (the compiler stores PNG instead).
    const std::vector<std::uint8_t> row(16384 * 4, 255);
    CHECK_FALSE(encode_webp(row, 16384, 1, {}));
    auto wide = encode_png(row, 16384, 1);
    REQUIRE(wide);
    back = decode_level(ImageFormat::Png, *wide, 16384, 1);
    REQUIRE(back);
    CHECK(*back == row);
}

TEST_CASE("level decoders refuse truncated, flipped and mis-sized files without crashing", "[textures]") {
    const auto texels = gradient(16, 16, 2);
    WebpSettings lossless;
    lossless.lossless = true;
    const std::pair<ImageFormat, fmt::Result<std::vector<std::uint8_t>>> files[] = {
        {ImageFormat::Png, encode_png(texels, 16, 16)},
        {ImageFormat::Webp, encode_webp(texels, 16, 16, {})},
        {ImageFormat::Webp, encode_webp(texels, 16, 16, lossless)},
    };
    for (const auto& [format, file] : files) {
        REQUIRE(file);
        CHECK_FALSE(decode_level(format, *file, 16, 8));  // not the level's size
        CHECK_FALSE(decode_level(format, *file, 8, 16));
        for (std::size_t n = 0; n < file->size(); ++n) {
            const std::vector<std::uint8_t> cut(file->begin(), file->begin() + static_cast<std::ptrdiff_t>(n));
            auto r = decode_level(format, cut, 16, 16);
            if (r) CHECK(r->size() == texels.size());  // a truncation past the image data may still decode
            if (n < file->size() / 2) CHECK_FALSE(r);
            if (!r) CHECK(r.error().code == fmt::ErrorCode::BadValue);
        }
        for (std::size_t i = 0; i < file->size(); ++i) {
            auto flipped = *file;
            flipped[i] ^= 0x5a;
            auto r = decode_level(format, flipped, 16, 16);
            if (r) CHECK(r->size() == texels.size());  // flips in entropy-coded data may decode
        }
    }
}

TEST_CASE("the mip filter is the exact-coverage box average of the level above", "[textures]") {
    // Linear: a brute-force average of each 2x2 block, then of a 3x3 (odd sizes keep every texel).
    const auto level = noise(8, 6, 2, 7);
    const auto next = next_mip_level(level, 8, 6, MipFilter::Linear);
    REQUIRE(next.size() == 4 * 3 * 4);
    for (std::uint32_t y = 0; y < 3; ++y)
        for (std::uint32_t x = 0; x < 4; ++x)
            for (int c = 0; c < 4; ++c) {
                double sum = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) sum += level[((2 * y + dy) * 8 + 2 * x + dx) * 4 + c];
                CHECK(std::abs(int{next[(y * 4 + x) * 4 + c]} - static_cast<int>(std::lround(sum / 4))) <= 0);
            }
    const auto three = noise(3, 3, 2, 9);
    const auto one = next_mip_level(three, 3, 3, MipFilter::Linear);
    for (int c = 0; c < 4; ++c) {
        double sum = 0;
        for (int t = 0; t < 9; ++t) sum += three[t * 4 + c];
        CHECK(std::abs(int{one[c]} - static_cast<int>(std::lround(sum / 9))) <= 1);
    }
    // sRGB in linear light: black and white average to linear 0.5 = sRGB 188 (not 128).
    const std::vector<std::uint8_t> bw{0, 0, 0, 0, 255, 255, 255, 255};
    const auto grey = next_mip_level(bw, 2, 1, MipFilter::Srgb);
    CHECK(grey == std::vector<std::uint8_t>{188, 188, 188, 128});
    // Unit vectors: +X and +Z average to (0.7071, 0, 0.7071) after renormalising.
    const std::vector<std::uint8_t> xz{255, 128, 128, 255, 128, 128, 255, 255};
    const auto n = next_mip_level(xz, 2, 1, MipFilter::UnitVector);
    CHECK(std::abs(int{n[0]} - 218) <= 1);
    CHECK(std::abs(int{n[1]} - 128) <= 1);
    CHECK(std::abs(int{n[2]} - 218) <= 1);
}

TEST_CASE("vmesh textures stored as WebP and PNG read back decoded, with regenerated levels", "[textures]") {
    const Mesh original = samples::sample_mesh();
    const Mesh encoded = samples::encoded_texture_sample_mesh();
    auto bytes = write(encoded);
    REQUIRE(bytes);
    auto back = read(*bytes);
    REQUIRE(back);
    REQUIRE(back->textures.size() == original.textures.size());
    // WebP, level 0 stored: the other levels are the mip filter of the decoded level 0.
    const Texture& webp = back->textures[0];
    CHECK(webp.encoding == TextureEncoding::Webp);
    CHECK(webp.stored.size() == 1);
    REQUIRE(webp.mips.size() == original.textures[0].mips.size());
    for (std::size_t l = 1; l < webp.mips.size(); ++l) {
        const auto expected = next_mip_level(webp.mips[l - 1], std::max(1u, webp.width >> (l - 1)),
                                             std::max(1u, webp.height >> (l - 1)), MipFilter::Srgb);
        CHECK(webp.mips[l] == expected);
    }
    // PNG, every level stored: exactly the original texels.
    const Texture& png = back->textures[1];
    CHECK(png.encoding == TextureEncoding::Png);
    CHECK(png.unit_vectors);
    CHECK(png.mips == original.textures[1].mips);
    // The reader keeps the files, so the file is canonical: written again, the same bytes.
    auto again = write(*back);
    REQUIRE(again);
    CHECK(*again == *bytes);
}

TEST_CASE("a corrupted texture file is an error naming its texture, level and offset", "[textures]") {
    auto bytes = write(samples::encoded_texture_sample_mesh());
    REQUIRE(bytes);
    // The first WebP file: its RIFF magic, found in the file.
    const std::uint8_t riff[4] = {'R', 'I', 'F', 'F'};
    const auto at = std::search(bytes->begin(), bytes->end(), riff, riff + 4) - bytes->begin();
    REQUIRE(at < static_cast<std::ptrdiff_t>(bytes->size()));
    for (std::size_t k : {0u, 12u, 20u, 30u}) {
        auto bad = *bytes;
        bad[static_cast<std::size_t>(at) + k] ^= 0xff;
        samples::repair_checksums(bad);
        auto r = read(bad);
        if (k == 30) {
            if (r) continue;  // a flip inside the entropy-coded data may still decode
        }
        REQUIRE_FALSE(r);
        CHECK(r.error().code == fmt::ErrorCode::BadValue);
        CHECK(r.error().offset >= static_cast<std::uint64_t>(at));
        CHECK_THAT(r.error().message, Catch::Contains("texture 0 level 0"));
    }
    // A level directory entry pointing past TEXD is a layout error, not a read out of bounds.
    auto bad = *bytes;
    const std::size_t dir = static_cast<std::size_t>(at) - 16;  // the one u32 entry, 16-aligned before the file
    bad[dir + 3] = 0x7f;
    samples::repair_checksums(bad);
    auto r = read(bad);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadLayout);
}

namespace {

// The process's peak resident memory so far, in MiB (each ctest case runs in its own process).
long peak_rss_mib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024;
}

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int s : {24, 16, 8, 0}) out.push_back(static_cast<std::uint8_t>(v >> s));
}
void put_le32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int s : {0, 8, 16, 24}) out.push_back(static_cast<std::uint8_t>(v >> s));
}

// A PNG whose IHDR declares w x h RGBA8 over `idat` bytes of IDAT (CRCs zero: the size checks
// come first), then IEND.
std::vector<std::uint8_t> hostile_png(std::uint32_t w, std::uint32_t h, std::uint32_t idat) {
    std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    put_be32(out, 13);
    out.insert(out.end(), {'I', 'H', 'D', 'R'});
    put_be32(out, w);
    put_be32(out, h);
    out.insert(out.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});
    put_be32(out, idat);
    out.insert(out.end(), {'I', 'D', 'A', 'T', 0x78, 0x9c});
    out.resize(out.size() + idat - 2 + 4, 0);
    put_be32(out, 0);
    out.insert(out.end(), {'I', 'E', 'N', 'D', 0, 0, 0, 0});
    return out;
}

// A lossless WebP header (RFC 9649, "VP8L") declaring w x h and a chunk of `declared` bytes, of
// which only the header is present.
std::vector<std::uint8_t> hostile_webp(std::uint32_t w, std::uint32_t h, std::uint32_t declared) {
    std::vector<std::uint8_t> out = {'R', 'I', 'F', 'F'};
    put_le32(out, declared + 12);
    out.insert(out.end(), {'W', 'E', 'B', 'P', 'V', 'P', '8', 'L'});
    put_le32(out, declared);
    out.push_back(0x2f);
    put_le32(out, (w - 1) | (h - 1) << 14);
    out.resize(out.size() + 16, 0);
    return out;
}

}  // namespace

TEST_CASE("a hostile 16384^2 header fails fast, before the 1 GiB level is allocated", "[textures]") {
    const long before = peak_rss_mib();
    // PNG: 64 IDAT bytes cannot hold 16384^2 texels (deflate's best ratio is 1032:1).
    const auto png = hostile_png(16384, 16384, 64);
    auto r = decode_level(ImageFormat::Png, png, 16384, 16384);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadValue);
    CHECK(r.error().offset == 33);  // the IDAT chunk
    CHECK_THAT(r.error().message, Catch::Contains("cannot hold a 16384x16384 image"));
    // A chunk that declares more bytes than the file has.
    auto cut = hostile_png(64, 64, 4000);
    cut.resize(200);
    r = decode_level(ImageFormat::Png, cut, 64, 64);
    REQUIRE_FALSE(r);
    CHECK(r.error().offset == 33);
    CHECK_THAT(r.error().message, Catch::Contains("declares 4000 bytes"));
    // WebP: a RIFF that declares a megabyte, with 37 bytes present.
    const auto webp = hostile_webp(16383, 16383, 1u << 20);
    r = decode_level(ImageFormat::Webp, webp, 16383, 16383);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadValue);
    INFO(r.error().message);
    CHECK(r.error().offset <= 16);

    // The same PNG as a vmesh texture: the reader names the texture, level, chunk and file offset.
    Mesh mesh = samples::sample_mesh();
    Texture& t = mesh.textures[0];
    t.width = t.height = kMaxTextureSize;
    t.encoding = TextureEncoding::Png;
    t.mips.clear();
    t.stored = {png};
    t.level_count = 15;
    auto bytes = write(mesh);
    REQUIRE(bytes);
    const std::uint8_t ihdr[4] = {'I', 'H', 'D', 'R'};
    const auto file_at = std::search(bytes->begin(), bytes->end(), ihdr, ihdr + 4) - bytes->begin() - 12;
    auto back = read(*bytes);
    REQUIRE_FALSE(back);
    CHECK(back.error().code == fmt::ErrorCode::BadValue);
    CHECK(back.error().offset == static_cast<std::uint64_t>(file_at) + 33);
    CHECK_THAT(back.error().message, Catch::Contains("texture 0 level 0 (TEXD, png file"));
    // Nothing near the 1 GiB the header asks for was touched.
    CHECK(peak_rss_mib() - before < 64);
}
