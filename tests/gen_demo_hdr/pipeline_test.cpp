// The whole pipeline through build_environment and run_tool: white furnace, single very bright
// texels (1e3..1e6, on an edge, a corner, a pole), all-black, tiny inputs, sanitising counts,
// thread-count independence, the .venv round trip and the command line's exit codes.
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cube_energy.h"
#include "scratch_dir.h"
#include "verve/formats/dfg.h"
#include "verve/formats/half.h"
#include "verve/formats/venv.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/pipeline.h"
#include "verve/gen_demo_hdr/sh.h"
#include "verve/gen_demo_hdr/tool.h"

using namespace verve::ibl;
using verve::ibl::test::luminance_energy;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
    return verve::test_support::scratch_dir("gen_demo_hdr_test_tmp");
}

fs::path write_exr(const std::string& name, const Image& image) {
    const fs::path p = temp_dir() / name;
    auto ok = save_image(p, image);
    REQUIRE(ok.ok());
    return p;
}

Built build(const fs::path& input, std::uint32_t size, bool fast = false) {
    Options o;
    o.input = input;
    o.input_display = input.filename().string();
    o.face_size = size;
    o.fast = fast;
    auto b = build_environment(o);
    INFO((b.ok() ? std::string() : b.error().message));
    REQUIRE(b.ok());
    return std::move(b.value());
}

bool all_finite(const verve::venv::Environment& env) {
    for (const auto& l : env.levels)
        for (std::uint16_t h : l.texels)
            if (!verve::fmt::half_is_finite(h)) return false;
    return true;
}

}  // namespace

TEST_CASE("white furnace through the whole pipeline", "[pipeline][furnace]") {
    Image im(64, 32);
    for (float& v : im.rgb) v = 1.0f;
    for (bool fast : {false, true}) {
        const Built b = build(write_exr("white.exr", im), 64, fast);
        REQUIRE(b.env.levels.size() == 3);  // 64, 32, 16: the chain stops at 16^2
        for (const auto& level : b.env.levels)
            for (std::size_t i = 0; i < level.texels.size(); ++i) {
                if (i % 4 == 3) continue;
                REQUIRE(std::fabs(verve::fmt::half_to_float(level.texels[i]) - 1.0f) <= 1e-3f);
            }
        // SH: the analytic irradiance of a constant 1 is pi, Lambert radiance 1, in every direction.
        for (const Vec3 d : {Vec3{0, 1, 0}, Vec3{0.48f, -0.6f, 0.64f}, Vec3{-1, 0, 0}})
            for (int c = 0; c < 3; ++c) CHECK(std::fabs(sh_eval(b.env.sh, d, c) - 1.0f) <= 1e-3f);
        CHECK(b.env.sh_window == 0.0f);
        CHECK(b.env.fast == fast);
    }
}

TEST_CASE("single very bright texels keep their energy at every level, never Inf", "[pipeline][energy]") {
    // A 6n x n strip: the texel is exactly one source texel. Positions: a face centre, an edge, a
    // corner, and the +Y pole (face centre of +Y).
    const std::uint32_t n = 32;
    struct Where {
        int face;
        std::uint32_t x, y;
        const char* what;
    };
    const Where places[] = {{4, 16, 16, "face centre"}, {0, 31, 16, "edge"}, {0, 31, 0, "corner"}, {2, 16, 16, "pole"}};
    for (const float value : {1e3f, 1e5f, 1e6f})
        for (const Where& w : places) {
            Image im(6 * n, n);
            float* p = &im.rgb[(std::size_t(w.y) * im.width + w.face * n + w.x) * 3];
            p[0] = p[1] = p[2] = value;
            const Built b = build(write_exr("spike.exr", im), 32);
            CHECK(all_finite(b.env));
            const double e0 = b.report.source_energy;
            for (std::size_t i = 0; i < b.env.levels.size(); ++i) {
                INFO(w.what << " value " << value << " level " << i);
                CHECK(luminance_energy(decode_level(b.env.levels[i], b.env.radiance_scale)) ==
                      Approx(e0).epsilon(0.01));
            }
        }
}

TEST_CASE("the radiance scale: bright environments are stored exactly, ordinary ones keep scale 1",
          "[pipeline][energy]") {
    CHECK(radiance_scale_for(0.0f) == 1.0f);
    CHECK(radiance_scale_for(32752.0f) == 1.0f);
    CHECK(radiance_scale_for(32753.0f) == 2.0f);
    CHECK(radiance_scale_for(1e6f) == 32.0f);
    Image dim(64, 32), bright(64, 32);
    for (float& v : dim.rgb) v = 2.0f;
    for (float& v : bright.rgb) v = 1e5f;  // a white furnace above the RGBA16F range
    CHECK(build(write_exr("constant_2.exr", dim), 16).env.radiance_scale == 1.0f);
    const Built b = build(write_exr("constant_1e5.exr", bright), 16);
    CHECK(b.env.radiance_scale == 4.0f);
    for (std::size_t i = 0; i < b.env.levels.size(); ++i) {
        INFO("level " << i);
        CHECK(b.report.levels[i].half_overflow == 0);
        const CubeMap stored = decode_level(b.env.levels[i], b.env.radiance_scale);
        for (const float v : stored.rgb) REQUIRE(std::fabs(v - 1e5f) <= 1e-3f * 1e5f);
    }
    // A 1e6 one-texel spike: level 0 holds it as it is (no spreading onto its neighbours).
    const std::uint32_t n = 16;
    Image strip(6 * n, n);
    float* p = &strip.rgb[(std::size_t(8) * strip.width + 4 * n + 8) * 3];
    p[0] = p[1] = p[2] = 1e6f;
    const Built s = build(write_exr("spike_1e6.exr", strip), n);
    CHECK(s.env.radiance_scale == 32.0f);
    float level0_max = 0;
    for (const float v : decode_level(s.env.levels[0], s.env.radiance_scale).rgb) level0_max = std::max(level0_max, v);
    CHECK(level0_max == Approx(1e6f).epsilon(1e-3));
    for (const LevelReport& l : s.report.levels) CHECK(l.half_overflow == 0);
}

TEST_CASE("a 1e5 texel on a black equirect keeps its energy", "[pipeline][energy]") {
    Image im(256, 128);
    float* p = &im.rgb[(std::size_t(40) * 256 + 100) * 3];
    p[0] = p[1] = p[2] = 1e5f;
    const Built b = build(write_exr("spike_equirect.exr", im), 32);
    CHECK(all_finite(b.env));
    // The equirect -> cube resampling is reported separately from the prefilter.
    CHECK(std::fabs(b.report.resample_energy_error) < 0.05);
    for (const auto& level : b.env.levels)
        CHECK(luminance_energy(decode_level(level, b.env.radiance_scale)) ==
              Approx(b.report.source_energy).epsilon(0.01));
}

TEST_CASE("all-black, 1x1 and 64x32 inputs", "[pipeline]") {
    Image black(64, 32);
    const Built b = build(write_exr("black.exr", black), 16);
    for (const auto& l : b.env.levels)
        for (std::size_t i = 0; i < l.texels.size(); ++i)
            if (i % 4 != 3) REQUIRE(l.texels[i] == 0);
    Image one(1, 1);
    one.rgb = {0.5f, 1.0f, 2.0f};
    const Built c = build(write_exr("one.exr", one), 8);
    CHECK(verve::fmt::half_to_float(c.env.levels.back().texels[2]) == Approx(2.0f).epsilon(1e-3));
}

TEST_CASE("NaN, Inf and negative texels are sanitised and counted", "[pipeline]") {
    Image im(64, 32);
    for (float& v : im.rgb) v = 0.25f;
    im.rgb[0] = std::nanf("");
    im.rgb[30] = INFINITY;
    im.rgb[31] = -INFINITY;  // the same texel: counted once as Inf
    im.rgb[61] = -2.0f;
    const fs::path p = write_exr("poison.exr", im);
    const Built b = build(p, 16);
    CHECK(b.report.sanitized.nan == 1);
    CHECK(b.report.sanitized.inf == 1);
    CHECK(b.report.sanitized.negative == 1);
    CHECK(b.env.source.nan_count == 1);
    REQUIRE(!b.diagnostics.empty());
    CHECK(b.diagnostics[0].code == "SanitizedTexels");
    CHECK(b.diagnostics[0].message.find("3 texels") != std::string::npos);
    CHECK(all_finite(b.env));
}

TEST_CASE("clamping compresses by luminance and keeps the hue", "[pipeline]") {
    Image im(64, 32);
    for (float& v : im.rgb) v = 0.1f;
    float* p = &im.rgb[(std::size_t(10) * 64 + 5) * 3];
    p[0] = 4000, p[1] = 2000, p[2] = 1000;
    Options o;
    o.input = write_exr("clamp.exr", im);
    o.input_display = "clamp.exr";
    o.face_size = 16;
    o.clamp_luminance = 100;
    auto b = build_environment(o);
    REQUIRE(b.ok());
    CHECK(b->report.clamped == 1);
    const float* q = &b->source.rgb[(std::size_t(10) * 64 + 5) * 3];
    CHECK(luminance(q[0], q[1], q[2]) == Approx(100));
    CHECK(q[0] / q[2] == Approx(4.0));
}

TEST_CASE("the environment does not depend on the thread count", "[pipeline][determinism]") {
    Options o;
    o.face_size = 32;
    o.studio_height = 64;
    o.studio.sun = true;
    std::vector<std::uint8_t> one, two;
    tbb::task_arena(1).execute([&] { one = verve::venv::write(build_environment(o).value().env).value(); });
    tbb::task_arena(2).execute([&] { two = verve::venv::write(build_environment(o).value().env).value(); });
    CHECK(one == two);
    // And it reads back as written.
    auto env = verve::venv::read(one);
    REQUIRE(env.ok());
    CHECK(env->levels.size() == 2);  // 32 and 16 (the smallest face)
    CHECK(verve::venv::min_face_size(*env) == 16);
    CHECK(env->level_texels == verve::venv::LevelTexels::CentreValue);
    CHECK(env->dfg_geometry == verve::venv::DfgGeometry::HeightCorrelatedSmith);
    CHECK(env->dfg.size == 64);
    // The stored DFG table is formats/dfg.h's, the one the runtime integrates when a file has none.
    const std::vector<float> table = verve::dfg::table(verve::dfg::kTableSize, verve::dfg::kTableSamples);
    REQUIRE(env->dfg.texels.size() == table.size());
    for (std::size_t i = 0; i < table.size(); ++i) REQUIRE(env->dfg.texels[i] == verve::fmt::float_to_half(table[i]));
}

TEST_CASE("the command line: exit codes and outputs", "[tool]") {
    const fs::path out = temp_dir() / "tool.venv";
    std::ostringstream so, se;
    ToolRequest ok;
    ok.options.face_size = 16;
    ok.options.studio_height = 32;
    ok.output = out;
    ok.report = temp_dir() / "tool.json";
    ok.options.compare_reference = true;
    ok.options.reference_texels = 64;
    CHECK(run_tool(ok, so, se) == 0);
    CHECK(fs::exists(out));
    CHECK(fs::exists(*ok.report));

    ToolRequest bad_size = ok;
    bad_size.options.face_size = 48;
    CHECK(run_tool(bad_size, so, se) == 2);
    ToolRequest bad_min = ok;
    bad_min.options.min_face_size = 12;
    CHECK(run_tool(bad_min, so, se) == 2);
    ToolRequest missing = ok;
    missing.options.input = temp_dir() / "does_not_exist.exr";
    missing.options.input_display = "does_not_exist.exr";
    CHECK(run_tool(missing, so, se) == 3);
    CHECK(se.str().find("does_not_exist.exr: error[UnreadableImage]") != std::string::npos);
    ToolRequest shape = ok;
    shape.options.input = write_exr("square.exr", Image(10, 7));
    shape.options.input_display = "square.exr";
    shape.report.reset();
    shape.options.compare_reference = false;
    CHECK(run_tool(shape, so, se) == 0);
    CHECK(se.str().find("square.exr: warning[NonStandardAspect]") != std::string::npos);
    ToolRequest empty = ok;
    const fs::path junk = temp_dir() / "junk.exr";
    { std::ofstream(junk) << "not an image"; }
    empty.options.input = junk;
    empty.options.input_display = "junk.exr";
    CHECK(run_tool(empty, so, se) == 3);
    ToolRequest space = ok;
    space.options.input_colorspace = "nonsense";
    CHECK(run_tool(space, so, se) == 2);
}

TEST_CASE("colour spaces: ACEScg white stays white, Rec.709 is the identity", "[colorspace]") {
    const auto m = to_rec709_matrix(color_space_by_name("acescg")->primaries);
    // Bradford-adapted white (1, 1, 1) maps to (1, 1, 1).
    for (int r = 0; r < 3; ++r)
        CHECK(m[std::size_t(r * 3)] + m[std::size_t(r * 3 + 1)] + m[std::size_t(r * 3 + 2)] ==
              Approx(1.0).epsilon(1e-4));
    // The published AP1 -> Rec.709 (D65, Bradford) first row is about (1.705, -0.622, -0.083).
    CHECK(m[0] == Approx(1.705).epsilon(2e-3));
    Image im(2, 1);
    im.rgb = {0.2f, 0.5f, 0.7f, 1, 1, 1};
    const Image before = im;
    auto ok = convert_to_working_space(im, *color_space_by_name("lin_rec709"));
    CHECK(ok.ok());
    CHECK(im.rgb == before.rgb);
    auto srgb = convert_to_working_space(im, *color_space_by_name("srgb"));
    REQUIRE(srgb.ok());
    CHECK(im.rgb[1] == Approx(0.214).epsilon(2e-3));  // sRGB 0.5 -> linear 0.214
}
