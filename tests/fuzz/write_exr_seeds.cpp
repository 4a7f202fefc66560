// write_exr_seeds DIR: the seeds of fuzz_exr (scripts/fuzz), written with OpenEXR itself so that no
// binary corpus is committed: 8 x 6 half RGB scanline files in every compression OpenEXR 3.1 has,
// a float one, one grey channel, RGBA, tiled files (one level, mipmapped, ripmapped) and a
// two-part file. Each is a few hundred bytes.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTiledOutputFile.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr int kW = 8, kH = 6;

struct Pixels {
    std::vector<float> f;
    std::vector<Imath::half> h;
    explicit Pixels(std::size_t channels) : f(std::size_t(kW) * kH * channels), h(f.size()) {
        for (std::size_t i = 0; i < f.size(); ++i) {
            f[i] = std::ldexp(1.0f + float(i % 7) / 8, int(i % 11) - 5);
            h[i] = Imath::half(f[i]);
        }
    }
};

Imf::Header make_header(const std::vector<std::string>& channels, Imf::PixelType type, Imf::Compression c) {
    Imf::Header header(kW, kH);
    header.compression() = c;
    for (const std::string& n : channels) header.channels().insert(n, Imf::Channel(type));
    return header;
}

Imf::FrameBuffer frame_buffer(const std::vector<std::string>& channels, Imf::PixelType type, Pixels& p) {
    Imf::FrameBuffer fb;
    const std::size_t nc = channels.size(), size = type == Imf::HALF ? 2 : 4;
    char* base = type == Imf::HALF ? reinterpret_cast<char*>(p.h.data()) : reinterpret_cast<char*>(p.f.data());
    for (std::size_t c = 0; c < nc; ++c)
        fb.insert(channels[c], Imf::Slice(type, base + c * size, nc * size, nc * size * kW));
    return fb;
}

void scanline(const fs::path& path, const std::vector<std::string>& channels, Imf::PixelType type, Imf::Compression c) {
    Pixels p(channels.size());
    Imf::OutputFile out(path.c_str(), make_header(channels, type, c));
    out.setFrameBuffer(frame_buffer(channels, type, p));
    out.writePixels(kH);
}

void tiled(const fs::path& path, Imf::LevelMode mode, Imf::Compression c) {
    const std::vector<std::string> channels = {"B", "G", "R"};
    Pixels p(channels.size());
    Imf::Header header = make_header(channels, Imf::HALF, c);
    header.setTileDescription(Imf::TileDescription(4, 4, mode, Imf::ROUND_DOWN));
    Imf::TiledOutputFile out(path.c_str(), header);
    out.setFrameBuffer(frame_buffer(channels, Imf::HALF, p));
    for (int ly = 0; ly < out.numYLevels(); ++ly)
        for (int lx = 0; lx < out.numXLevels(); ++lx) {
            if (mode == Imf::MIPMAP_LEVELS && lx != ly) continue;
            // Every level from the level 0 pixels: what they hold does not matter to the fuzzer.
            Imf::FrameBuffer fb;
            std::vector<Imath::half> level(std::size_t(out.levelWidth(lx)) * out.levelHeight(ly) * 3,
                                           Imath::half(0.5f));
            for (std::size_t ch = 0; ch < 3; ++ch)
                fb.insert(channels[ch], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(level.data() + ch), 6,
                                                   6 * std::size_t(out.levelWidth(lx))));
            out.setFrameBuffer(fb);
            out.writeTiles(0, out.numXTiles(lx) - 1, 0, out.numYTiles(ly) - 1, lx, ly);
        }
}

void two_parts(const fs::path& path) {
    const std::vector<std::string> channels = {"B", "G", "R"};
    std::vector<Imf::Header> headers = {make_header(channels, Imf::HALF, Imf::ZIP_COMPRESSION),
                                        make_header(channels, Imf::FLOAT, Imf::RLE_COMPRESSION)};
    headers[0].setName("beauty");
    headers[0].setType(Imf::SCANLINEIMAGE);
    headers[1].setName("second");
    headers[1].setType(Imf::SCANLINEIMAGE);
    Imf::MultiPartOutputFile out(path.c_str(), headers.data(), int(headers.size()));
    Pixels p(channels.size());
    for (int part = 0; part < 2; ++part) {
        Imf::OutputPart o(out, part);
        o.setFrameBuffer(frame_buffer(channels, part == 0 ? Imf::HALF : Imf::FLOAT, p));
        o.writePixels(kH);
    }
}

int write_seeds(const fs::path& dir) {
    try {
        fs::create_directories(dir);
        const char* names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};
        for (int c = 0; c < Imf::NUM_COMPRESSION_METHODS; ++c)
            scanline(dir / (std::string("rgb_half_") + names[c] + ".exr"), {"B", "G", "R"}, Imf::HALF,
                     Imf::Compression(c));
        scanline(dir / "rgb_float_zip.exr", {"B", "G", "R"}, Imf::FLOAT, Imf::ZIP_COMPRESSION);
        scanline(dir / "grey_piz.exr", {"Y"}, Imf::HALF, Imf::PIZ_COMPRESSION);
        scanline(dir / "rgba_dwaa.exr", {"A", "B", "G", "R"}, Imf::HALF, Imf::DWAA_COMPRESSION);
        tiled(dir / "tiled_one_zip.exr", Imf::ONE_LEVEL, Imf::ZIP_COMPRESSION);
        tiled(dir / "tiled_mip_none.exr", Imf::MIPMAP_LEVELS, Imf::NO_COMPRESSION);
        tiled(dir / "tiled_rip_rle.exr", Imf::RIPMAP_LEVELS, Imf::RLE_COMPRESSION);
        two_parts(dir / "two_parts.exr");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "write_exr_seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2) return write_seeds(argv[1]);
    std::fprintf(stderr, "usage: write_exr_seeds DIR\n");
    return 2;
}
