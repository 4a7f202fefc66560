// The OpenEXR reader (exr.h) against OpenImageIO, the oracle it replaces for speed: the same floats
// bit for bit (NaN and Inf included) and the same metadata on the corpus and on files written here
// with OpenEXR (half and float, scanline and tiled, an offset data window, one grey channel,
// chromaticities), and what it must decline or refuse (hostile layouts: exr_layout_test.cpp).
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <tbb/task_arena.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "scratch_dir.h"
#include "verve/gen_demo_hdr/exr.h"
#include "verve/gen_demo_hdr/load.h"

using namespace verve::ibl;
namespace fs = std::filesystem;

namespace {

fs::path exr_temp(const std::string& name) {
    return verve::test_support::scratch_dir("gen_demo_hdr_exr_test") / name;
}

// Ours and OpenImageIO's, field by field; the floats as bits (NaN == NaN here).
void check_same_as_openimageio(const fs::path& p) {
    INFO(p.string());
    const auto read = read_exr(p);
    REQUIRE(read.ok());
    const std::optional<LoadedImage>& ours = *read;
    REQUIRE(ours);
    auto theirs = load_image_openimageio(p);
    REQUIRE(theirs.ok());
    REQUIRE(ours->image.width == theirs->image.width);
    REQUIRE(ours->image.height == theirs->image.height);
    REQUIRE(ours->image.rgb.size() == theirs->image.rgb.size());
    CHECK(std::memcmp(ours->image.rgb.data(), theirs->image.rgb.data(), ours->image.rgb.size() * sizeof(float)) == 0);
    CHECK(ours->format == theirs->format);
    CHECK(ours->compression == theirs->compression);
    REQUIRE(ours->metadata_space.has_value() == theirs->metadata_space.has_value());
    if (ours->metadata_space) {
        CHECK(ours->metadata_space->name == theirs->metadata_space->name);
        CHECK(ours->metadata_space->primaries == theirs->metadata_space->primaries);
    }
}

// A w x h pattern with values over half's range, subnormals, NaN, Inf and negatives.
float value_at(int x, int y, int c) {
    const int k = (x * 7 + y * 13 + c * 5) % 23;
    if (k == 0) return std::numeric_limits<float>::quiet_NaN();
    if (k == 1) return -std::numeric_limits<float>::infinity();
    if (k == 2) return -0.5f;
    if (k == 3) return 1e-6f;
    return std::ldexp(1.0f + float(x % 5) / 8, (x + 3 * y + c) % 40 - 20);
}

struct ExrSpec {
    std::vector<std::string> channels = {"R", "G", "B"};
    Imf::PixelType type = Imf::FLOAT;
    Imf::Compression compression = Imf::ZIP_COMPRESSION;
    bool tiled = false;
    Imf::LevelMode levels = Imf::ONE_LEVEL;  // tiled: every level is written (level 0's pixels, cropped)
    int x0 = 0, y0 = 0;                      // data window origin
    bool chromaticities = false;
};

fs::path write_test_exr(const std::string& name, const ExrSpec& s, int w = 37, int h = 21) {
    const fs::path p = exr_temp(name);
    const Imath::Box2i dw({s.x0, s.y0}, {s.x0 + w - 1, s.y0 + h - 1});
    Imf::Header header(dw, dw);
    header.compression() = s.compression;
    for (const std::string& c : s.channels) header.channels().insert(c, Imf::Channel(s.type));
    if (s.chromaticities)
        Imf::addChromaticities(
            header, Imf::Chromaticities({0.713f, 0.293f}, {0.165f, 0.830f}, {0.128f, 0.044f}, {0.32168f, 0.33767f}));
    const std::size_t nc = s.channels.size();
    std::vector<float> f(std::size_t(w) * h * nc);
    std::vector<Imath::half> hv(f.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (std::size_t c = 0; c < nc; ++c) {
                const std::size_t i = (std::size_t(y) * w + x) * nc + c;
                f[i] = value_at(x, y, int(c));
                hv[i] = Imath::half(f[i]);
            }
    Imf::FrameBuffer fb;
    const std::size_t size = s.type == Imf::HALF ? sizeof(Imath::half) : sizeof(float);
    char* base = s.type == Imf::HALF ? reinterpret_cast<char*>(hv.data()) : reinterpret_cast<char*>(f.data());
    for (std::size_t c = 0; c < nc; ++c)
        fb.insert(s.channels[c], Imf::Slice::Make(s.type, base + c * size, dw, nc * size, nc * size * std::size_t(w)));
    if (s.tiled) {
        header.setTileDescription(Imf::TileDescription(16, 8, s.levels, Imf::ROUND_UP));
        Imf::TiledOutputFile out(p.c_str(), header);
        out.setFrameBuffer(fb);
        for (int ly = 0; ly < out.numYLevels(); ++ly)
            for (int lx = 0; lx < out.numXLevels(); ++lx)
                if (s.levels != Imf::MIPMAP_LEVELS || lx == ly)
                    out.writeTiles(0, out.numXTiles(lx) - 1, 0, out.numYTiles(ly) - 1, lx, ly);
    } else {
        Imf::OutputFile out(p.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(h);
    }
    return p;
}

// Two scanline parts (half ZIP, then float PIZ): both read part 0.
fs::path write_two_part_exr(const std::string& name, int w = 19, int h = 40) {
    const fs::path p = exr_temp(name);
    std::vector<Imf::Header> headers;
    for (int part = 0; part < 2; ++part) {
        Imf::Header header(w, h);
        header.compression() = part == 0 ? Imf::ZIP_COMPRESSION : Imf::PIZ_COMPRESSION;
        for (const char* c : {"R", "G", "B"})
            header.channels().insert(c, Imf::Channel(part == 0 ? Imf::HALF : Imf::FLOAT));
        header.setName(part == 0 ? "beauty" : "second");
        header.setType(Imf::SCANLINEIMAGE);
        headers.push_back(header);
    }
    Imf::MultiPartOutputFile out(p.c_str(), headers.data(), 2);
    std::vector<float> f(std::size_t(w) * h * 3);
    std::vector<Imath::half> hv(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
        hv[i] = Imath::half(f[i] = value_at(int(i / 3 % std::size_t(w)), int(i / 3 / std::size_t(w)), int(i % 3)));
    for (int part = 0; part < 2; ++part) {
        Imf::FrameBuffer fb;
        const Imf::PixelType type = part == 0 ? Imf::HALF : Imf::FLOAT;
        const std::size_t size = part == 0 ? 2 : 4;
        char* base = part == 0 ? reinterpret_cast<char*>(hv.data()) : reinterpret_cast<char*>(f.data());
        for (std::size_t c = 0; c < 3; ++c)
            fb.insert(std::string(1, "RGB"[c]), Imf::Slice(type, base + c * size, 3 * size, 3 * size * std::size_t(w)));
        Imf::OutputPart o(out, part);
        o.setFrameBuffer(fb);
        o.writePixels(h);
    }
    return p;
}

}  // namespace

TEST_CASE("exr: the same floats and metadata as OpenImageIO", "[exr]") {
    check_same_as_openimageio(write_test_exr("float_zip.exr", {}));
    check_same_as_openimageio(write_test_exr("half_piz.exr", {.type = Imf::HALF, .compression = Imf::PIZ_COMPRESSION}));
    check_same_as_openimageio(
        write_test_exr("rgba_half_dwab.exr",
                       {.channels = {"A", "B", "G", "R"}, .type = Imf::HALF, .compression = Imf::DWAB_COMPRESSION}));
    check_same_as_openimageio(write_test_exr("tiled_float.exr", {.tiled = true}));
    check_same_as_openimageio(write_test_exr("tiled_mipmap.exr", {.tiled = true, .levels = Imf::MIPMAP_LEVELS}));
    check_same_as_openimageio(write_test_exr("tiled_ripmap.exr", {.tiled = true, .levels = Imf::RIPMAP_LEVELS}));
    check_same_as_openimageio(
        write_test_exr("offset_window.exr", {.compression = Imf::NO_COMPRESSION, .x0 = -5, .y0 = 9}));
    check_same_as_openimageio(write_test_exr("grey_y.exr", {.channels = {"Y"}, .type = Imf::HALF}));
    check_same_as_openimageio(write_test_exr("chromaticities.exr", {.chromaticities = true}));
    check_same_as_openimageio(write_two_part_exr("two_parts.exr"));
    // The stress table's synthetic inputs are written this way (save_image: float, zip).
    Image im(64, 32);
    for (std::size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = float(i % 97) * 0.25f;
    const fs::path saved = exr_temp("saved.exr");
    REQUIRE(save_image(saved, im).ok());
    check_same_as_openimageio(saved);
    const auto back = read_exr(saved);
    REQUIRE((back.ok() && *back));
    CHECK((*back)->image.rgb == im.rgb);
}

TEST_CASE("exr: the floats do not depend on the caller's thread limit", "[exr][determinism]") {
    // 300 rows of 16-row ZIP chunks and of 8-row tiles: many blocks for the threads to share.
    for (const bool tiled : {false, true}) {
        const fs::path p = write_test_exr(tiled ? "threads_tiled.exr" : "threads.exr", {.tiled = tiled}, 40, 300);
        std::vector<std::vector<float>> images;
        for (const int threads : {1, 2, 5}) {
            tbb::task_arena arena(threads);
            const auto r = arena.execute([&] { return read_exr(p); });
            REQUIRE((r.ok() && *r));
            const auto& rgb = (*r)->image.rgb;
            images.emplace_back(rgb.begin(), rgb.end());
        }
        for (const auto& im : images) CHECK(std::memcmp(im.data(), images[0].data(), im.size() * sizeof(float)) == 0);
        check_same_as_openimageio(p);
    }
}

TEST_CASE("exr: every corpus OpenEXR decodes as OpenImageIO decodes it", "[exr][corpus]") {
    const fs::path dir = fs::path(VERVE_CORPUS_DIR) / "hdr";
    if (!fs::is_directory(dir)) {
        WARN("skipped: the corpus is not at " << dir.string());
        return;
    }
    int checked = 0;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".exr") check_same_as_openimageio(e.path()), ++checked;
    CHECK(checked > 0);
}

// Declined: read, no error, no image (OpenImageIO decides).
bool declined(const fs::path& p) {
    const auto r = read_exr(p);
    return r.ok() && !*r;
}

TEST_CASE("exr: declines what it leaves to OpenImageIO, refuses what is broken", "[exr]") {
    // Neither R, G, B nor a single channel; a UINT channel; layer-named channels.
    CHECK(declined(write_test_exr("two_channels.exr", {.channels = {"R", "G"}})));
    CHECK(declined(write_test_exr("uint.exr", {.channels = {"R", "G", "B"}, .type = Imf::UINT})));
    CHECK(declined(write_test_exr("layers.exr", {.channels = {"diffuse.R", "diffuse.G", "diffuse.B"}})));
    // Not OpenEXR at all; a missing file.
    const fs::path text = exr_temp("not_exr.exr");
    std::ofstream(text) << "#?RADIANCE\n";
    CHECK(declined(text));
    CHECK(declined(exr_temp("missing.exr")));
    // Truncated: refused (never handed to OpenImageIO); corrupted: decoded or refused, never a crash.
    const fs::path whole = write_test_exr("whole.exr", {}, 64, 64);
    std::vector<char> bytes(fs::file_size(whole));
    std::ifstream(whole, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
    for (const std::size_t keep : {std::size_t(4), std::size_t(60), bytes.size() / 2, bytes.size() - 1}) {
        INFO("truncated to " << keep);
        const fs::path cut = exr_temp("cut.exr");
        std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(keep));
        const auto ours = read_exr(cut);
        REQUIRE_FALSE(ours.ok());
        CHECK(ours.error().exit == verve::diag::ExitCode::InvalidInput);
        CHECK(ours.error().offset.has_value());
    }
    for (std::size_t at = 300; at < bytes.size(); at += 97) {
        std::vector<char> bad = bytes;
        bad[at] = char(bad[at] ^ 0x5a);
        const fs::path p = exr_temp("flipped.exr");
        std::ofstream(p, std::ios::binary).write(bad.data(), std::streamsize(bad.size()));
        (void)read_exr(p);  // must return (decoded, declined or refused), not crash
    }
}
