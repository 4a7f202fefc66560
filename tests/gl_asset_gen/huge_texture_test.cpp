// A 16384^2 texture (WebGL2's common MAX_TEXTURE_SIZE) through the whole tool: a real source
// image compiles with --max-texture-size in bounded memory, and a hostile header over a few bytes
// fails fast. Peak memory is the child process's, from getrusage (each ctest case is its own process).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <cstdio>

#include <jpeglib.h>
#include <sys/resource.h>
#include <zlib.h>

#include "buildsys_support.h"
#include "test_gltf.h"
#include "verve/formats/file_io.h"
#include "verve/formats/vmesh.h"

namespace fs = std::filesystem;
namespace t = verve::gl_asset_gen::test;

namespace {

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int s : {24, 16, 8, 0}) out.push_back(static_cast<std::uint8_t>(v >> s));
}

void put_chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
    put_be32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put_be32(out, static_cast<std::uint32_t>(crc32(0, out.data() + start, static_cast<uInt>(out.size() - start))));
}

// A size x size palette PNG of 1 bit per texel: a checkerboard of 8 x 8 blocks, palette entry 0
// red, 1 blue. Written with zlib (not the code under test), a few hundred kB for a 16384^2 image.
std::vector<std::uint8_t> checker_png(std::uint32_t size) {
    std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<std::uint8_t> ihdr;
    put_be32(ihdr, size);
    put_be32(ihdr, size);
    ihdr.insert(ihdr.end(), {1, 3, 0, 0, 0});
    put_chunk(out, "IHDR", ihdr);
    put_chunk(out, "PLTE", {255, 0, 0, 0, 0, 255});
    const std::size_t row = 1 + size / 8;
    std::vector<std::uint8_t> raw(row * size, 0);
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::size_t x = 1; x < row; ++x) raw[y * row + x] = ((x - 1 + y / 8) % 2) ? 0xff : 0x00;
    uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> packed(packed_size);
    REQUIRE(compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) == Z_OK);
    packed.resize(packed_size);
    put_chunk(out, "IDAT", packed);
    put_chunk(out, "IEND", {});
    return out;
}

// A 16 x 16 grey baseline JPEG (libjpeg-turbo's encoder, not the code under test).
std::vector<std::uint8_t> small_jpeg() {
    jpeg_compress_struct c{};
    jpeg_error_mgr e{};
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    unsigned char* out = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&c, &out, &size);
    c.image_width = c.image_height = 16;
    c.input_components = 1;
    c.in_color_space = JCS_GRAYSCALE;
    jpeg_set_defaults(&c);
    jpeg_start_compress(&c, TRUE);
    std::vector<std::uint8_t> row(16, 128);
    while (c.next_scanline < 16) {
        JSAMPROW r = row.data();
        jpeg_write_scanlines(&c, &r, 1);
    }
    jpeg_finish_compress(&c);
    std::vector<std::uint8_t> bytes(out, out + size);
    jpeg_destroy_compress(&c);
    std::free(out);
    return bytes;
}

// The quad of test_gltf.h with a base colour texture from the external file `image`.
void write_textured_quad(const fs::path& gltf, const std::string& image) {
    auto j = t::quad_document({}, 0);
    j["images"] = {{{"uri", image}}};
    j["textures"] = {{{"source", 0}}};
    j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    std::ofstream(gltf) << j.dump();
}

// The largest child's peak so far (this process's children only: under ctest, this test case's; the
// hostile case comes first for a plain run of the whole executable).
long children_peak_rss_mib() {
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    return usage.ru_maxrss / 1024;
}

}  // namespace

TEST_CASE("a hostile 16384^2 image header fails fast with a diagnostic", "[textures]") {
    const fs::path dir = t::fresh_dir("huge_texture_hostile");
    auto png = checker_png(64);
    png[16] = 0, png[17] = 0, png[18] = 0x40, png[19] = 0;  // IHDR width 16384
    png[20] = 0, png[21] = 0, png[22] = 0x40, png[23] = 0;  // and height; 64^2 of data
    std::ofstream(dir / "hostile.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    write_textured_quad(dir / "quad.gltf", "hostile.png");
    std::string text;
    // The default --max-memory (8 GiB) admits a 16384^2 8-bit image (about 6.4 GB estimated), so the
    // decoder's own check is what refuses it.
    CHECK(t::shell(t::quote(GL_ASSET_GEN_EXE) + " quad.gltf -o quad.vmesh", &text, dir) == 1);
    CHECK_THAT(text, Catch::Contains("error[ImageDecodeError]"));
    CHECK_THAT(text, Catch::Contains("/images/0"));
    CHECK_THAT(text, Catch::Contains("cannot hold a 16384x16384 image"));
    CHECK(children_peak_rss_mib() < 200);
    CHECK_FALSE(fs::exists(dir / "quad.vmesh"));

    // A JPEG whose frame header (SOF0) declares 16384^2 over a 16^2 image's few hundred bytes.
    auto jpeg = small_jpeg();
    std::size_t sof = 2;
    while (sof + 9 < jpeg.size() && !(jpeg[sof] == 0xff && jpeg[sof + 1] == 0xc0)) ++sof;
    REQUIRE(sof + 9 < jpeg.size());
    jpeg[sof + 5] = 0x40, jpeg[sof + 6] = 0;  // height 16384
    jpeg[sof + 7] = 0x40, jpeg[sof + 8] = 0;  // width 16384
    std::ofstream(dir / "hostile.jpg", std::ios::binary)
        .write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
    write_textured_quad(dir / "quad_jpeg.gltf", "hostile.jpg");
    CHECK(t::shell(t::quote(GL_ASSET_GEN_EXE) + " quad_jpeg.gltf -o quad.vmesh", &text, dir) == 1);
    CHECK_THAT(text, Catch::Contains("error[ImageDecodeError]"));
    CHECK_THAT(text, Catch::Contains("cannot hold a 16384x16384 image"));
    CHECK(children_peak_rss_mib() < 200);
}

TEST_CASE("a real 16384^2 source compiles with --max-texture-size in bounded memory", "[textures]") {
    const fs::path dir = t::fresh_dir("huge_texture_real");
    const auto png = checker_png(16384);
    std::ofstream(dir / "checker.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    write_textured_quad(dir / "quad.gltf", "checker.png");
    std::string text;
    const int rc = t::shell(t::quote(GL_ASSET_GEN_EXE) +
                                " quad.gltf -o quad.vmesh --max-texture-size 1024 "
                                "--texture-encoding png --jobs 1",
                            &text, dir);
    INFO(text);
    REQUIRE(rc == 0);
    // 16384^2 decoded RGBA8 is 1 GiB, held once; the downscale streams rows (no float copy of the
    // source, which would be 4 GiB a copy).
    const long peak = children_peak_rss_mib();
    INFO("peak " << peak << " MiB");
    CHECK(peak < 1400);
    auto bytes = verve::fmt::read_file(dir / "quad.vmesh");
    REQUIRE(bytes);
    auto mesh = verve::vmesh::read(*bytes);
    REQUIRE(mesh);
    REQUIRE(mesh->textures.size() == 1);
    const auto& tex = mesh->textures[0];
    CHECK(tex.width == 1024);
    CHECK(tex.height == 1024);
    // Each texel covers 16 x 16 source texels, half red, half blue: linear (0.5, 0, 0.5), sRGB 188.
    bool exact = true;
    for (std::size_t i = 0; i < tex.mips[0].size(); i += 4)
        exact = exact && tex.mips[0][i] == 188 && tex.mips[0][i + 1] == 0 && tex.mips[0][i + 2] == 188 &&
                tex.mips[0][i + 3] == 255;
    CHECK(exact);
}
