// read_png and write_png: a round trip, and formats/' PNG errors (code, file, offset) passed through.
#include <catch2/catch.hpp>

#include <filesystem>

#include "scratch_dir.h"
#include "verve/formats/file_io.h"
#include "verve/formats/texture_codec.h"
#include "verve/runtime/image.h"

using namespace verve;
namespace fs = std::filesystem;

TEST_CASE("read_png reads what write_png wrote and reports a bad PNG with formats/' code and offset", "[image]") {
    const fs::path dir = verve::test_support::scratch_dir("runtime_image_test");
    runtime::Image image{3, 2, std::vector<std::uint8_t>(3 * 2 * 4)};
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = static_cast<std::uint8_t>(i * 7);
    REQUIRE(runtime::write_png(dir / "ok.png", image).ok());
    const auto back = runtime::read_png(dir / "ok.png");
    REQUIRE(back.ok());
    CHECK(back->width == 3);
    CHECK(back->height == 2);
    CHECK(back->rgba == image.rgba);

    auto bytes = fmt::read_file(dir / "ok.png");
    REQUIRE(bytes.ok());
    std::vector<std::uint8_t> huge = *bytes;
    huge[16] = 0x7f;  // the IHDR width's high byte: far over 16384
    std::vector<std::uint8_t> truncated(bytes->begin(), bytes->end() - 20);
    for (const auto& damaged : {huge, truncated, std::vector<std::uint8_t>{'n', 'o', 't'}}) {
        const auto expected = vmesh::decode_png_file(damaged);
        REQUIRE_FALSE(expected.ok());
        REQUIRE(fmt::write_file_atomic(dir / "bad.png", damaged).ok());
        const auto bad = runtime::read_png(dir / "bad.png");
        REQUIRE_FALSE(bad.ok());
        CHECK(bad.error().code == "BadValue");
        CHECK(bad.error().exit == diag::ExitCode::InvalidInput);
        CHECK(bad.error().file == (dir / "bad.png").string());
        CHECK(bad.error().offset == expected.error().offset);
    }
    CHECK(vmesh::decode_png_file(huge).error().offset == 16);
    const auto missing = runtime::read_png(dir / "missing.png");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == "IoError");
    CHECK(missing.error().exit == diag::ExitCode::Io);
    fs::remove_all(dir);
}
