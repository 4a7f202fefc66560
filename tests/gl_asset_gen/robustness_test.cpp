// Corrupted inputs give diagnostics, never a crash: every 13th prefix of a sample .glb and 300 seeded
// random byte flips, through load, validate and compile (scripts/test runs it under ASan + UBSan).
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/validate/validate.h"

using namespace verve::gl_asset_gen;

namespace {

void try_compile(const std::vector<std::uint8_t>& bytes) {
    verve::diag::Reporter r;
    auto doc = load_from_memory(bytes, "corrupt.glb", ".", r);
    if (!doc) {
        CHECK(r.has_errors());
        return;
    }
    auto c = compile(*doc, Options{}, r);
    if (!c) CHECK(r.has_errors());
}

}  // namespace

TEST_CASE("corrupted .glb files give diagnostics, never a crash", "[robustness]") {
    const auto file = verve::fmt::read_file(std::filesystem::path(VERVE_SOURCE_DIR) / "sample-inputs/hierarchy.glb");
    REQUIRE(file);
    const std::vector<std::uint8_t>& good = *file;
    for (std::size_t n = 0; n < good.size(); n += 13) {
        try_compile(std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)));
    }
    // Flips in the binary chunk (positions, normals, UVs, indices). The JSON (with the images, as
    // data: URIs) is left intact: OpenImageIO 2.4 leaks its error message on a corrupt PNG, which
    // the sanitizer build reports; the image decoder's own error path is tested in textures_test.
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, good.data() + 12, 4);
    const std::size_t bin_start = 20 + std::size_t{json_length} + 8;
    REQUIRE(bin_start < good.size());
    std::mt19937 rng(12345);
    for (int k = 0; k < 300; ++k) {
        std::vector<std::uint8_t> bad = good;
        for (int f = 0; f < 4; ++f) {
            const std::size_t at = std::uniform_int_distribution<std::size_t>(bin_start, bad.size() - 1)(rng);
            bad[at] = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 255)(rng));
        }
        try_compile(bad);
    }
}
