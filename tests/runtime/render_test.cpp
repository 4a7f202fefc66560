// The GL replay on Mesa's surfaceless EGL: streams replayed without GL errors, shadows, morphs,
// instancing, picking, determinism. 128x128 or smaller.
#include <catch2/catch.hpp>

#include "render_support.h"
#include "test_scenes.h"
#include "verve/formats/half.h"
#include "verve/runtime/gl_context.h"

using namespace verve;
using namespace verve::runtime;
using test::project;

namespace {

FrameOptions frame_at(float yaw, float pitch, float distance, Vec3 target) {
    return test::frame_at(yaw, pitch, distance, target, 128);
}

}  // namespace

TEST_CASE("the context is OpenGL ES 3.x through EGL", "[gl]") {
    auto ctx = GlContext::create();
    REQUIRE(ctx.ok());
    CHECK((*ctx)->version().rfind("OpenGL ES 3.", 0) == 0);
}

TEST_CASE("mixed materials: two programs, two draws, no GL error", "[gl]") {
    const Scene scene = test::scene_of(test::mixed_materials());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    const FrameOptions f = frame_at(20, -25, 4.5f, {0, 0.6f, 0});
    auto img = (*r)->render(f);
    if (!img.ok()) FAIL(img.error().code << ": " << img.error().message);
    CHECK((*r)->last_stats().programs == 2);
    CHECK((*r)->last_stats().draws == 2);
    // Both cubes are drawn: their centres are not the background grey.
    const Image& im = *img;
    const auto bg = im.pixel(0, 0);
    for (const Vec3 c : {Vec3{-1, 0.6f, 0.6f}, Vec3{1, 0.6f, 0.6f}}) {
        const auto [x, y] = project(f, c);
        const auto p = im.pixel(x, y);
        CHECK((p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]));
    }
}

TEST_CASE("picking names the node under a pixel", "[gl][pick]") {
    const Scene scene = test::scene_of(test::mixed_materials());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    const FrameOptions f = frame_at(0, -20, 5, {0, 0.6f, 0});
    const auto [lx, ly] = project(f, {-1, 0.6f, 0.6f});
    const auto [rx, ry] = project(f, {1, 0.6f, 0.6f});
    auto left = (*r)->pick(f, lx, ly), right = (*r)->pick(f, rx, ry), corner = (*r)->pick(f, 0, 0);
    REQUIRE(left.ok());
    REQUIRE(right.ok());
    REQUIRE(corner.ok());
    CHECK(*left == 0);
    CHECK(*right == 1);
    CHECK(*corner == -1);
    CHECK_FALSE((*r)->pick(f, 128, 0).ok());
}

TEST_CASE("the directional light's shadow map darkens the floor behind the cube", "[gl][shadow]") {
    const Scene scene = test::scene_of(test::cube_on_floor());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame_at(30, -35, 6, {0, 0.5f, 0});
    auto sun = parse_light("dir:-0.3,-1,0.6,3");
    REQUIRE(sun.ok());
    f.lights = {*sun};
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    // (-0.27, 0, 0.84) is in the cube's shadow along the light; (1.5, 0, 0.84) is not.
    const auto [sx, sy] = project(f, {-0.27f, 0, 0.84f});
    const auto [lx, ly] = project(f, {1.5f, 0, 0.84f});
    const float shadowed = test::luminance(*img, sx, sy), lit = test::luminance(*img, lx, ly);
    INFO("shadowed " << shadowed << " lit " << lit);
    CHECK(shadowed < 0.6f * lit);
}

TEST_CASE("16x16 grid renders in one instanced draw", "[gl][instancing]") {
    const Scene scene = test::scene_of(test::instanced_grid());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame_at(30, -40, 24, {0, 0, 0});
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    CHECK((*r)->last_stats().draws == 1);
    // Instances at both far corners of the grid are drawn.
    for (const Vec3 c : {Vec3{-7.5f, 0.3f, -7.5f}, Vec3{7.5f, 0.3f, 7.5f}}) {
        const auto [x, y] = project(f, c);
        auto id = (*r)->pick(f, x, y);
        REQUIRE(id.ok());
        CHECK(*id == 0);
    }
}

TEST_CASE("morph weights 0 and 1 differ where the target moves", "[gl][morph]") {
    const Scene scene = test::scene_of(test::morph_cube());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame_at(30, -20, 4, {0, 0.7f, 0});
    f.morph_weights = {0};
    auto rest = (*r)->render(f);
    f.morph_weights = {1};
    auto lifted = (*r)->render(f);
    REQUIRE(rest.ok());
    REQUIRE(lifted.ok());
    CHECK(differing_pixels(*rest, *lifted) > 200);
    // Between the rest top (y = 1) and the lifted top (y = 1.5): background at 0, cube at 1.
    const auto [x, y] = project(f, {0, 1.3f, 0.5f});
    f.morph_weights = {0};
    auto id_rest = (*r)->pick(f, x, y);
    f.morph_weights = {1};
    auto id_lifted = (*r)->pick(f, x, y);
    REQUIRE(id_rest.ok());
    REQUIRE(id_lifted.ok());
    CHECK(*id_rest == -1);
    CHECK(*id_lifted == 0);
}

TEST_CASE("renders are deterministic across runs and renderers", "[gl]") {
    const Scene scene = test::scene_of(test::mixed_materials());
    auto a = Renderer::create(scene);
    REQUIRE(a.ok());
    const FrameOptions f = frame_at(20, -25, 4.5f, {0, 0.6f, 0});
    auto first = (*a)->render(f);
    auto second = (*a)->render(f);
    a->reset();
    auto b = Renderer::create(scene);
    REQUIRE(b.ok());
    auto third = (*b)->render(f);
    REQUIRE(first.ok());
    REQUIRE(second.ok());
    REQUIRE(third.ok());
    CHECK(first->rgba == second->rgba);
    CHECK(first->rgba == third->rgba);
}

TEST_CASE("bad frames are refused with codes", "[gl]") {
    const Scene scene = test::scene_of(test::cube_on_floor());
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f;
    f.width = 0;
    auto e = (*r)->render(f);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().code == "BadOption");
    FrameOptions g;
    Light rect;
    rect.kind = LightKind::Rect;
    g.lights = {rect};
    auto m = (*r)->render(g);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().code == "MissingLtc");
}

TEST_CASE("sRGB maps are decoded by the sampler: sRGB 188 renders like linear 128", "[gl][srgb]") {
    // Both encode a linear base colour of about 0.502; a missing decode would render the sRGB
    // map as 188/255 = 0.737 instead.
    auto render_with = [](std::uint8_t value, bool srgb) {
        vmesh::Mesh mesh = test::mixed_materials();
        vmesh::Texture t;
        t.width = t.height = 1;
        t.srgb = srgb;
        t.mips = {{value, value, value, 255}};
        mesh.textures[0] = t;
        mesh.materials[1].base_color_factor = {1, 1, 1, 1};
        Scene scene = test::scene_of(std::move(mesh));
        auto r = Renderer::create(scene);
        REQUIRE(r.ok());
        FrameOptions f = frame_at(0, -20, 5, {0, 0.6f, 0});
        f.tonemap = false;
        auto img = (*r)->render(f);
        REQUIRE(img.ok());
        const auto [x, y] = project(f, {1, 0.6f, 0.6f});  // the base-only cube's front face
        return srgb_to_linear(img->pixel(x, y)[1]);
    };
    const float srgb = render_with(188, true), linear = render_with(128, false), wrong = render_with(188, false);
    INFO("sRGB map " << srgb << ", linear map " << linear << ", sRGB bytes read as linear " << wrong);
    CHECK(std::abs(srgb - linear) < 0.01f);
    CHECK(wrong > linear * 1.2f);
}

TEST_CASE("point and spot lights light the floor inside their reach only", "[gl][lights]") {
    const Scene scene = test::scene_of(test::cube_on_floor(), 0.05f);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame_at(30, -45, 7, {0, 0, 0});
    f.lights = {};
    auto dark = (*r)->render(f);
    auto point = parse_light("point:1.8,0.6,1.8,2");
    auto spot = parse_light("spot:-1.8,1.5,1.8,0,-1,0,6,10,15");
    REQUIRE(point.ok());
    REQUIRE(spot.ok());
    f.lights = {*point};
    auto lit_point = (*r)->render(f);
    f.lights = {*spot};
    auto lit_spot = (*r)->render(f);
    REQUIRE(dark.ok());
    REQUIRE(lit_point.ok());
    REQUIRE(lit_spot.ok());
    const auto [px, py] = project(f, {1.8f, 0, 1.8f});   // under the point light
    const auto [sx, sy] = project(f, {-1.8f, 0, 1.8f});  // in the spot's cone
    const auto [ox, oy] = project(f, {-1.8f, 0, 0.9f});  // 31 degrees off the spot's axis: outside
    CHECK(test::luminance(*lit_point, px, py) > 3 * test::luminance(*dark, px, py));
    CHECK(test::luminance(*lit_spot, sx, sy) > 3 * test::luminance(*dark, sx, sy));
    CHECK(test::luminance(*lit_spot, ox, oy) == Approx(test::luminance(*dark, ox, oy)).epsilon(0.02));
    // Inverse-square falloff: the point light is dimmer farther away on the floor.
    const auto [fx, fy] = project(f, {0.8f, 0, 2.6f});
    CHECK(test::luminance(*lit_point, fx, fy) < test::luminance(*lit_point, px, py));
}

TEST_CASE("a venv with a partial mip chain and its own DFG table replays without GL errors", "[gl][ibl]") {
    Scene scene = test::scene_of(test::mixed_materials());
    venv::Environment env = constant_environment(0.5f, 8);
    env.levels.resize(2);  // 8 and 4 texels: not the full chain
    env.levels[1].roughness = 1.0f;
    env.dfg.size = 4;
    for (int i = 0; i < 4 * 4; ++i) {
        env.dfg.texels.push_back(fmt::float_to_half(0.9f));
        env.dfg.texels.push_back(fmt::float_to_half(0.05f));
    }
    REQUIRE(venv::validate(env).ok());
    scene.environment = env;
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    auto img = (*r)->render(frame_at(20, -25, 4.5f, {0, 0.6f, 0}));
    if (!img.ok()) FAIL(img.error().code << ": " << img.error().message);
    CHECK((*r)->stream(frame_at(20, -25, 4.5f, {0, 0.6f, 0})).ibl_levels == 2);
}

TEST_CASE("the first spot light casts a perspective shadow map", "[gl][shadow]") {
    const Scene scene = test::scene_of(test::cube_on_floor(), 0.02f);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    FrameOptions f = frame_at(0, -45, 7, {0.5f, 0, 0});
    // From (-2, 2.5, 0) towards (0.8, 0, 0): the cube's shadow covers the floor for x in (0.5, 2.17).
    auto spot = parse_light("spot:-2,2.5,0,2.8,-2.5,0,8,30,40");
    REQUIRE(spot.ok());
    f.lights = {*spot};
    const Stream s = (*r)->stream(f);
    CHECK(s.features.shadow);  // the first spot casts without ,shadow (no light is marked)
    CHECK(dump(s, scene.mesh).find("SET_LIGHTS count=1 kinds=spot shadow=1 area=0") != std::string::npos);
    CHECK(dump(s, scene.mesh).find("SHADOW_PASS light=0 kind=spot tile=0 culled=0 draws=2") != std::string::npos);
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    const auto [sx, sy] = project(f, {1.3f, 0, 0});     // behind the cube, 4.7 degrees off axis
    const auto [lx, ly] = project(f, {1.3f, 0, 1.2f});  // in the cone, 16.8 degrees off axis, lit
    const float shadowed = test::luminance(*img, sx, sy), lit = test::luminance(*img, lx, ly);
    INFO("shadowed " << shadowed << " lit " << lit);
    CHECK(shadowed < 0.5f * lit);
}

TEST_CASE("the venv radiance scale multiplies the cube: 0.125 x 4 renders like 0.5", "[gl][ibl]") {
    // Specular reflections and the background read the cube; the SH (never scaled) stay the same.
    Scene plain = test::scene_of(test::mixed_materials());
    plain.environment = constant_environment(0.5f, 8);
    Scene scaled = plain;
    venv::Environment env = constant_environment(0.125f, 8);
    env.sh = plain.environment.sh;
    env.radiance_scale = 4.0f;
    REQUIRE(venv::validate(env).ok());
    scaled.environment = env;
    const FrameOptions f = frame_at(20, -25, 4.5f, {0, 0.6f, 0});
    auto a = Renderer::create(plain);
    auto b = Renderer::create(scaled);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    auto ia = (*a)->render(f);
    auto ib = (*b)->render(f);
    REQUIRE(ia.ok());
    REQUIRE(ib.ok());
    CHECK(psnr(*ia, *ib) > 50.0);  // the same picture up to rounding
    // Without the scale the reflections and the background would be 4x darker.
    scaled.environment.radiance_scale = 1.0f;
    auto c = Renderer::create(scaled);
    REQUIRE(c.ok());
    auto ic = (*c)->render(f);
    REQUIRE(ic.ok());
    CHECK(psnr(*ia, *ic) < 30.0);
}
