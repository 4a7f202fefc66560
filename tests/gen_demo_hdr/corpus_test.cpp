// The ../shared/corpus/hdr inputs, read in place: every file gives a valid, finite .venv, the
// poisoned ones a warning with counts; the real environments meet the error budget (relative RMSE
// against the brute-force reference at most 1% full, 3% fast, every level) at a reduced size.
#include <catch2/catch.hpp>

#include <filesystem>

#include "verve/formats/half.h"
#include "verve/formats/venv.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/pipeline.h"
#include "verve/gen_demo_hdr/rgbe.h"

using namespace verve::ibl;
namespace fs = std::filesystem;

namespace {

fs::path corpus_hdr() {
    return fs::path(VERVE_CORPUS_DIR) / "hdr";
}

bool have_corpus() {
    if (fs::is_directory(corpus_hdr())) return true;
    WARN("skipped: the corpus is not at " << corpus_hdr().string());
    return false;
}

Built build(const std::string& name, std::uint32_t size, bool fast, bool reference) {
    Options o;
    o.input = corpus_hdr() / name;
    o.input_display = name;
    o.face_size = size;
    o.fast = fast;
    o.compare_reference = reference;
    o.reference_texels = 256;
    auto b = build_environment(o);
    INFO(name << ": " << (b.ok() ? std::string() : b.error().message));
    REQUIRE(b.ok());
    return std::move(b.value());
}

}  // namespace

TEST_CASE("every corpus HDR/EXR gives a finite, valid environment", "[corpus]") {
    if (!have_corpus()) return;
    for (const auto& entry : fs::directory_iterator(corpus_hdr())) {
        const std::string name = entry.path().filename().string();
        INFO(name);
        const Built b = build(name, 32, false, false);
        CHECK(verve::venv::validate(b.env).ok());
        for (const auto& l : b.env.levels)
            for (std::uint16_t h : l.texels) REQUIRE(verve::fmt::half_is_finite(h));
        // Energy is kept at every level, also where the radiance exceeds RGBA16F (the venv
        // radiance scale): WideFloatRange, a fifth of the sphere near 1e38, first compressed to
        // the 4.2e6 input ceiling with an OutOfRange warning, keeps the energy of what remains.
        for (const auto& l : b.report.levels) CHECK(std::fabs(l.energy_error) < 0.01);
        if (b.report.range_compressed > 0) {
            bool warned = false;
            for (const auto& d : b.diagnostics) warned = warned || d.code == "OutOfRange";
            CHECK(warned);
            CHECK(b.env.radiance_scale > 1.0f);
        }
        const bool poisoned = b.report.sanitized.total() > 0;
        if (poisoned) {
            bool warned = false;
            for (const auto& d : b.diagnostics) warned = warned || d.code == "SanitizedTexels";
            CHECK(warned);
        }
        if (name == "BrightRingsNanInf.exr") CHECK(b.report.sanitized.nan + b.report.sanitized.inf > 0);
    }
}

TEST_CASE("every real corpus environment meets the error budget at every level", "[corpus][error]") {
    // As a shader reads the levels (texel centres, against the brute-force reference, reference.h),
    // at 128^2 (levels 128, 64, 32, 16: roughness 0, 1/3, 2/3, 1): relative RMSE at most 1% full and
    // 3% fast, energy within 1%. (The built-in studio: reference_test.cpp.)
    if (!have_corpus()) return;
    for (const char* name : {"royal_esplanade_1k.hdr", "rooitou_park_1k.hdr", "studio_small_03_1k.hdr", "sky_dwab.exr"})
        for (const bool fast : {false, true}) {
            const Built b = build(name, 128, fast, true);
            REQUIRE(b.report.levels.size() == 4);
            for (const LevelReport& l : b.report.levels) {
                INFO(name << (fast ? " fast" : " full") << " level size " << l.size << " rmse " << l.rel_rmse
                          << " energy " << l.energy_error);
                CHECK(l.rel_rmse <= (fast ? 0.03 : 0.01));
                CHECK(std::fabs(l.energy_error) <= 0.01);
            }
        }
}

TEST_CASE("the RGBE decoder reads the corpus's .hdr files as OpenImageIO does", "[corpus][rgbe]") {
    if (!have_corpus()) return;
    for (const char* name : {"royal_esplanade_1k.hdr", "rooitou_park_1k.hdr", "studio_small_03_1k.hdr"}) {
        INFO(name);
        const auto ours = read_rgbe(corpus_hdr() / name);
        REQUIRE(ours);
        auto theirs = load_image_openimageio(corpus_hdr() / name);
        REQUIRE(theirs.ok());
        REQUIRE(ours->width == theirs->image.width);
        REQUIRE(ours->height == theirs->image.height);
        CHECK(ours->rgb == theirs->image.rgb);  // bit-identical floats
        // Neither reports a colour space other than the default linear Rec.709.
        CHECK((!theirs->metadata_space || theirs->metadata_space->name == "lin_rec709"));
    }
}
