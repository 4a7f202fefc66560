// The RGBE (.hdr) decoder against OpenImageIO (the oracle it replaces for speed) and against
// hand-encoded files, and what it must decline.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "scratch_dir.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/rgbe.h"

using namespace verve::ibl;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Pixel {
    std::uint8_t r, g, b, e;
};

// A deterministic test pattern with runs (for RLE) and noise (for literals), zero exponents
// included.
std::vector<Pixel> pattern(std::uint32_t w, std::uint32_t h) {
    std::vector<Pixel> px(std::size_t(w) * h);
    std::mt19937 rng(7);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            Pixel& p = px[std::size_t(y) * w + x];
            if (x < w / 3) {
                p = {200, 100, 50, std::uint8_t(128 + y % 4)};
            } else {
                p = {std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(100 + rng() % 60)};
                if (x % 17 == 0) p.e = 0;
            }
        }
    return px;
}

std::string header(std::uint32_t w, std::uint32_t h, const std::string& extra = "") {
    return "#?RADIANCE\n# test\n" + extra + "FORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(h) + " +X " +
           std::to_string(w) + "\n";
}

Bytes encode(const std::vector<Pixel>& px, std::uint32_t w, std::uint32_t h, bool rle, const std::string& extra = "") {
    const std::string head = header(w, h, extra);
    Bytes out(head.begin(), head.end());
    for (std::uint32_t y = 0; y < h; ++y) {
        const Pixel* row = &px[std::size_t(y) * w];
        if (!rle) {
            for (std::uint32_t x = 0; x < w; ++x) out.insert(out.end(), {row[x].r, row[x].g, row[x].b, row[x].e});
            continue;
        }
        out.insert(out.end(), {2, 2, std::uint8_t(w >> 8), std::uint8_t(w & 255)});
        for (int c = 0; c < 4; ++c) {
            auto val = [&](std::uint32_t x) {
                const Pixel& p = row[x];
                return c == 0 ? p.r : c == 1 ? p.g : c == 2 ? p.b : p.e;
            };
            std::uint32_t x = 0;
            while (x < w) {
                std::uint32_t run = 1;
                while (x + run < w && run < 127 && val(x + run) == val(x)) ++run;
                if (run >= 4) {
                    out.push_back(std::uint8_t(128 + run));
                    out.push_back(val(x));
                    x += run;
                } else {
                    std::uint32_t n = 0;
                    while (x + n < w && n < 128) {
                        std::uint32_t r = 1;
                        while (x + n + r < w && r < 4 && val(x + n + r) == val(x + n)) ++r;
                        if (r >= 4) break;
                        ++n;
                    }
                    if (n == 0) n = 1;
                    out.push_back(std::uint8_t(n));
                    for (std::uint32_t k = 0; k < n; ++k) out.push_back(val(x + k));
                    x += n;
                }
            }
        }
    }
    return out;
}

fs::path write_temp(const std::string& name, const Bytes& bytes) {
    const fs::path dir = verve::test_support::scratch_dir("gen_demo_hdr_rgbe_test");
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return p;
}

void check_same_floats(const Image& a, const Image& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    CHECK(a.rgb == b.rgb);
}

}  // namespace

TEST_CASE("rgbe: hand-encoded flat and run-length files decode to m * 2^(e - 136)", "[rgbe]") {
    const std::uint32_t w = 40, h = 5;
    const auto px = pattern(w, h);
    for (const bool rle : {false, true}) {
        INFO((rle ? "rle" : "flat"));
        const auto img = decode_rgbe(encode(px, w, h, rle));
        REQUIRE(img);
        REQUIRE(img->width == w);
        REQUIRE(img->height == h);
        for (std::size_t i = 0; i < px.size(); ++i) {
            const Pixel& p = px[i];
            const double f = p.e == 0 ? 0.0 : std::ldexp(1.0, int(p.e) - 136);
            CHECK(img->rgb[i * 3] == float(p.r * f));
            CHECK(img->rgb[i * 3 + 1] == float(p.g * f));
            CHECK(img->rgb[i * 3 + 2] == float(p.b * f));
        }
    }
}

TEST_CASE("rgbe: scanlines decode in bands: run-length then flat, declines found in a late band", "[rgbe]") {
    // 100 scanlines: several bands of the parallel decoder (rgbe.cpp), the first 37 run-length
    // encoded, the rest flat (Ward's rule: once flat, flat to the end).
    const std::uint32_t w = 40, h = 100, rle_rows = 37;
    const auto px = pattern(w, h);
    const std::vector<Pixel> top(px.begin(), px.begin() + std::ptrdiff_t(w * rle_rows));
    const std::vector<Pixel> rest(px.begin() + std::ptrdiff_t(w * rle_rows), px.end());
    const Bytes a = encode(top, w, rle_rows, true), b = encode(rest, w, h - rle_rows, false);
    const std::string head = header(w, h);
    Bytes mixed(head.begin(), head.end());
    mixed.insert(mixed.end(), a.begin() + std::ptrdiff_t(header(w, rle_rows).size()), a.end());
    const std::size_t flat_at = mixed.size();
    mixed.insert(mixed.end(), b.begin() + std::ptrdiff_t(header(w, h - rle_rows).size()), b.end());
    const auto img = decode_rgbe(mixed);
    REQUIRE(img);
    for (std::size_t i = 0; i < px.size(); ++i) {
        const Pixel& p = px[i];
        const double f = p.e == 0 ? 0.0 : std::ldexp(1.0, int(p.e) - 136);
        REQUIRE(img->rgb[i * 3] == float(p.r * f));
        REQUIRE(img->rgb[i * 3 + 1] == float(p.g * f));
        REQUIRE(img->rgb[i * 3 + 2] == float(p.b * f));
    }
    // An old-style run in scanline 90 (a band decoded while the scan went on) declines the file.
    Bytes old = mixed;
    const std::size_t at = flat_at + std::size_t(90 - rle_rows) * w * 4 + 8;
    old[at] = old[at + 1] = old[at + 2] = 1;
    CHECK_FALSE(decode_rgbe(old));
    // So does a file cut in its last scanline, after every earlier band was handed out.
    CHECK_FALSE(decode_rgbe(Bytes(mixed.begin(), mixed.end() - 3)));
}

TEST_CASE("rgbe: the same floats as OpenImageIO", "[rgbe]") {
    const std::uint32_t w = 300, h = 7;
    const auto px = pattern(w, h);
    for (const bool rle : {false, true}) {
        const fs::path p = write_temp(rle ? "rle.hdr" : "flat.hdr", encode(px, w, h, rle));
        const auto ours = read_rgbe(p);
        REQUIRE(ours);
        auto theirs = load_image_openimageio(p);
        REQUIRE(theirs.ok());
        check_same_floats(*ours, theirs->image);
    }
}

TEST_CASE("rgbe: declines what it leaves to OpenImageIO", "[rgbe]") {
    const std::uint32_t w = 16, h = 2;
    const auto px = pattern(w, h);
    CHECK(decode_rgbe(encode(px, w, h, true)));
    CHECK(decode_rgbe(encode(px, w, h, true, "GAMMA=1\nEXPOSURE=1.0\nPRIMARIES=0 0 0 0 0 0 0 0\n")));
    CHECK_FALSE(decode_rgbe(encode(px, w, h, true, "GAMMA=2.2\n")));
    CHECK_FALSE(decode_rgbe(encode(px, w, h, true, "EXPOSURE=0.5\n")));
    Bytes xyze = encode(px, w, h, false);
    const std::string rgbe = "32-bit_rle_rgbe", xyz = "32-bit_rle_xyze";
    std::memcpy(&xyze[std::string(xyze.begin(), xyze.end()).find(rgbe)], xyz.data(), xyz.size());
    CHECK_FALSE(decode_rgbe(xyze));
    Bytes flipped = encode(px, w, h, false);
    flipped[std::string(flipped.begin(), flipped.end()).find("-Y")] = '+';
    CHECK_FALSE(decode_rgbe(flipped));
    Bytes old_rle = encode(px, w, h, false);
    const std::size_t data = old_rle.size() - std::size_t(w) * h * 4;
    old_rle[data + 4] = old_rle[data + 5] = old_rle[data + 6] = 1;  // pixel 1 = (1, 1, 1, n): an old-style run
    CHECK_FALSE(decode_rgbe(old_rle));
    Bytes exr = {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0};
    CHECK_FALSE(decode_rgbe(exr));
}

TEST_CASE("rgbe: truncated and corrupted files are declined or decoded, never overrun", "[rgbe]") {
    const std::uint32_t w = 64, h = 4;
    const auto px = pattern(w, h);
    for (const bool rle : {false, true}) {
        const Bytes full = encode(px, w, h, rle);
        for (std::size_t n = 0; n < full.size(); ++n) {
            const Bytes cut(full.begin(), full.begin() + std::ptrdiff_t(n));
            INFO("truncated to " << n);
            CHECK_FALSE(decode_rgbe(cut));
        }
        std::mt19937 rng(11);
        for (int k = 0; k < 2000; ++k) {
            Bytes bad = full;
            bad[rng() % bad.size()] ^= std::uint8_t(1u << (rng() % 8));
            const auto img = decode_rgbe(bad);  // ASan/UBSan builds check the reads
            if (img) CHECK(img->rgb.size() == std::size_t(img->width) * img->height * 3);
        }
    }
    // A resolution the data cannot hold is refused before allocating for it.
    const std::string huge = header(16384, 8192);
    CHECK_FALSE(decode_rgbe(Bytes(huge.begin(), huge.end())));
}
