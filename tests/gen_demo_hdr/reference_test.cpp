// The --report reference: its brute-force integral against a closed-form case, and the pipeline's
// levels against it as a shader reads them (texel centres, point values, every level).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cube_fill.h"
#include "verve/formats/half.h"
#include "verve/gen_demo_hdr/ggx.h"
#include "verve/gen_demo_hdr/pipeline.h"
#include "verve/gen_demo_hdr/reference.h"

using namespace verve::ibl;

namespace {

// m1 = int K(c) c dl / int K(c) dl over the sphere (K = prefilter_kernel), by the midpoint rule
// in c = n.l (dl = 2 pi dc): the prefiltered value of L(l) = b.l is (b.n) m1.
double first_moment(float roughness) {
    const double alpha = double(roughness) * roughness;
    const int steps = 200000;
    double num = 0, den = 0;
    for (int i = 0; i < steps; ++i) {
        const double c = (i + 0.5) / steps;
        const double x = 0.5 * (1 + c), d = x * (alpha * alpha - 1) + 1;
        const double k = c / (d * d);
        num += k * c, den += k;
    }
    return num / den;
}

}  // namespace

TEST_CASE("reference: the brute-force integral of a linear environment has the closed form", "[reference]") {
    // L(l) = (1 + l.x, 2 + 0.5 l.y, 1 - 0.75 l.z), set at the texel centres of a 128^2 cube.
    const CubeMap c = test::cube_of(128, [](const Vec3& d) {
        return Vec3{1 + d[0], 2 + 0.5f * d[1], 1 - 0.75f * d[2]};
    });
    const std::vector<Vec3> dirs = {{1, 0, 0}, {0, -1, 0}, {0.6f, 0.48f, -0.64f}, {0.57735f, 0.57735f, 0.57735f}};
    for (const float r : {0.25f, 0.5f, 1.0f}) {
        const double m1 = first_moment(r);
        const std::vector<Vec3> got = reference_values(c, r, dirs);
        for (std::size_t i = 0; i < dirs.size(); ++i) {
            INFO("roughness " << r << " direction " << i);
            CHECK(got[i][0] == Approx(1 + m1 * dirs[i][0]).margin(2e-3));
            CHECK(got[i][1] == Approx(2 + 0.5 * m1 * dirs[i][1]).margin(2e-3));
            CHECK(got[i][2] == Approx(1 - 0.75 * m1 * dirs[i][2]).margin(2e-3));
        }
    }
}

TEST_CASE("reference: every level as a shader reads it is within the error budget", "[reference][error]") {
    // The built-in studio with its sun (the hard case for sampling), 64^2 down to 16^2, full and
    // fast: texels compared at their centres against the brute-force sum.
    for (const bool fast : {false, true}) {
        Options o;
        o.face_size = 64;
        o.studio_height = 256;
        o.studio.sun = true;
        o.fast = fast;
        o.compare_reference = true;
        o.reference_texels = 6 * 16 * 16;  // every texel of the roughest level, a stratified subset of the others
        o.keep_source = true;
        auto b = build_environment(o);
        REQUIRE(b.ok());
        REQUIRE(b->report.levels.size() == 3);
        for (const LevelReport& l : b->report.levels) {
            INFO((fast ? "fast" : "full") << " level size " << l.size << " rmse " << l.rel_rmse);
            REQUIRE(l.has_error);
            CHECK(l.texels_compared == std::min(6u * 16 * 16, 6 * l.size * l.size));
            CHECK(l.rel_rmse <= (fast ? 0.03 : 0.01));
            CHECK(std::fabs(l.energy_error) < 0.01);
        }
        // The roughest level read at one texel centre, recomputed here from the source: the
        // stored texel is the value in that direction (a 16^2 face, no footprint mean).
        const auto& level = b->env.levels[2];
        const PrefilterSource& src = *b->prefilter_source;
        const Vec3 d = texel_direction(3, level.size, 5, 9);
        const std::size_t at = ((std::size_t(3) * level.size + 9) * level.size + 5) * 4;
        const float stored = verve::fmt::half_to_float(level.texels[at + 1]) * b->env.radiance_scale;
        const std::uint32_t q = reference_source_size(src.mips().front().size, 1.0f);
        CHECK(stored == Approx(reference_values(src.mip(q), 1.0f, {d})[0][1]).epsilon(0.01));
    }
}
