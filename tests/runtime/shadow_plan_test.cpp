// The shadow plan without GL: which lights cast, cascades, the point atlas, shadow-pass culling
// (SHADOW_PASS lines), and the clip planes of an explicit camera.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_scenes.h"
#include "verve/runtime/camera.h"
#include "verve/runtime/cull.h"
#include "verve/runtime/draw_stream.h"

using namespace verve;
using namespace verve::runtime;

namespace {

Light light(const char* text) {
    auto l = parse_light(text);
    REQUIRE(l.ok());
    return *l;
}

Stream stream_with(const vmesh::Mesh& mesh, const Camera& camera, std::vector<Light> lights) {
    StreamInput in;
    in.mesh = &mesh;
    in.view_projection = multiply(projection_matrix(camera, 1.0f), view_matrix(camera));
    in.eye = eye_position(camera);
    in.lights = std::move(lights);
    in.camera = camera;
    in.shadow_tile_size = 512;
    return build_stream(in);
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
    std::vector<std::string> out;
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t end = text.find('\n', at);
        const std::string line = text.substr(at, end - at);
        if (line.rfind(prefix, 0) == 0) out.push_back(line);
        if (end == std::string::npos) break;
        at = end + 1;
    }
    return out;
}

}  // namespace

TEST_CASE("`,shadow` marks a light of every kind as casting, and unmarked the old defaults cast", "[options][shadow]") {
    for (const char* text :
         {"dir:0,-1,0,2,shadow", "point:0,2,0,5,shadow", "point:0,2,0,5,8,shadow", "spot:0,3,0,0,-1,0,10,15,25,shadow",
          "spot:0,3,0,0,-1,0,10,15,25,8,shadow", "rect:0,2,0,0.5,0,0,0,0,0.5,4,shadow",
          "point:0,2,0,5,shadow@1,0.5,0.5", "point:0,2,0,5@1,0.5,0.5,shadow"}) {
        INFO(text);
        const Light l = light(text);
        CHECK(l.casts_shadow);
    }
    CHECK(light("point:0,2,0,5,8,shadow").range == 8);
    CHECK(light("point:0,2,0,5@1,0.5,0.5,shadow").color.y == 0.5f);
    CHECK_FALSE(light("point:0,2,0,5").casts_shadow);
    for (const char* bad : {"point:0,2,0,shadow", "point:0,2,0,5,shadow,8", "dir:0,-1,0,2,shadows",
                            "point:0,2,0,5,,shadow", "spot:0,3,0,0,-1,0,10,15,shadow"}) {
        INFO(bad);
        CHECK_FALSE(parse_light(bad).ok());
    }
    // Without any `,shadow` the first directional and the first spot light cast.
    const std::vector<Light> unmarked = {light("point:0,2,0,5"), light("dir:0,-1,0,2"),
                                         light("spot:0,3,0,0,-1,0,10,15,25"), light("dir:1,-1,0,2"),
                                         light("spot:1,3,0,0,-1,0,10,15,25")};
    CHECK(shadow_casters(unmarked) == std::vector<bool>{false, true, true, false, false});
    std::vector<Light> marked = unmarked;
    marked[0].casts_shadow = true;
    CHECK(shadow_casters(marked) == std::vector<bool>{true, false, false, false, false});
    CHECK(default_lights().front().casts_shadow);
}

TEST_CASE("each casting light gets its own passes and tiles", "[shadow]") {
    const vmesh::Mesh mesh = test::cube_on_floor();
    const Camera cam = auto_camera(scene_bounds(mesh), 1.0f);
    const Stream s = stream_with(mesh, cam,
                                 {light("dir:0.3,-1,0.2,2,shadow"), light("spot:-2,3,0,1,-1,0,8,20,30,shadow"),
                                  light("point:1,2.5,1,6,shadow"), light("point:-1,2.5,1,6")});
    const ShadowPlan& p = s.shadows;
    CHECK(p.sun_cascades == 1);  // a compact scene: far / near inside the scene <= 8
    CHECK(p.depth_tiles == 2);   // the cascade, the spot
    CHECK(p.point_casters == 1);
    CHECK(p.passes.size() == 1 + 1 + 6);
    CHECK(p.slot_tile[0] == 1);   // punctual slot 0 is the spot
    CHECK(p.slot_point[1] == 0);  // slot 1 the first point light, caster 0
    CHECK(p.slot_point[2] == -1);
    CHECK(p.casters() == 3);
    const std::string text = dump(s, mesh);
    const auto passes = lines_starting(text, "SHADOW_PASS");
    REQUIRE(passes.size() == 8);
    CHECK(passes[0] == "SHADOW_PASS light=0 kind=directional cascade=0/1 tile=0 culled=0 draws=2");
    CHECK(passes[1] == "SHADOW_PASS light=1 kind=spot tile=1 culled=0 draws=2");
    CHECK(passes[2].rfind("SHADOW_PASS light=2 kind=point face=+x tile=0 ", 0) == 0);
    CHECK(passes[7].rfind("SHADOW_PASS light=2 kind=point face=-z tile=5 ", 0) == 0);
    // Shadow passes come first, then the main stream; SET_LIGHTS counts the casters.
    CHECK(text.find("SHADOW_PASS") < text.find("SET_PIPELINE"));
    CHECK(text.find("SET_LIGHTS count=4 kinds=directional,spot,point,point shadow=3 area=0") != std::string::npos);
}

TEST_CASE("a caster outside a shadow frustum is culled from that pass only", "[stream][cull][shadow]") {
    const vmesh::Mesh mesh = test::cube_floor_aside();
    const Camera cam = auto_camera(scene_bounds(mesh), 1.0f);
    // A narrow spot straight down on the cube: its cone (20 degrees) misses "Aside" at x = -2.5.
    const Stream s =
        stream_with(mesh, cam, {light("dir:0.3,-1,0.2,2,shadow"), light("spot:0,3,0,0,-1,0,8,15,20,shadow")});
    CHECK(s.culled_nodes == 0);  // the camera sees all three
    const ShadowPlan& p = s.shadows;
    REQUIRE(p.passes.size() == 2);
    const ShadowPass& sun = p.passes[0];
    const ShadowPass& spot = p.passes[1];
    CHECK(sun.culled_nodes == 0);
    CHECK(spot.culled_nodes == 1);
    CHECK(spot.visible == std::vector<bool>{true, true, false});
    CHECK(spot.draws == 2);
    // The frustum test agrees with the geometry: the spot's frustum does not hold Aside's box.
    CHECK_FALSE(box_visible(frustum_from_matrix(spot.view_projection), {-2.8f, 0, -0.3f}, {-2.2f, 0.6f, 0.3f}));
    const std::string text = dump(s, mesh);
    CHECK(text.find("SHADOW_PASS light=0 kind=directional cascade=0/1 tile=0 culled=0 draws=3\n") != std::string::npos);
    CHECK(text.find("SHADOW_PASS light=1 kind=spot tile=1 culled=1 draws=2\n") != std::string::npos);
    CHECK(text.find("DRAW_PBR node=2 name=\"Aside\"") != std::string::npos);  // still in the main pass
    // With culling off, every pass draws everything.
    StreamInput in;
    in.mesh = &mesh;
    in.lights = {light("spot:0,3,0,0,-1,0,8,15,20,shadow")};
    in.cull = false;
    CHECK(build_stream(in).shadows.passes[0].culled_nodes == 0);
}

TEST_CASE("a point light's faces cull what lies on the other side, with four point casters at most", "[cull][shadow]") {
    const vmesh::Mesh mesh = test::near_and_far();  // Near at the origin, Far at x = 1000
    StreamInput in;
    in.mesh = &mesh;
    in.lights = {light("point:500,0,0,5,shadow")};
    const Stream s = build_stream(in);
    REQUIRE(s.shadows.passes.size() == 6);
    const ShadowPass& px = s.shadows.passes[0];  // +x: sees Far only
    const ShadowPass& nx = s.shadows.passes[1];  // -x: sees Near only
    CHECK(px.visible == std::vector<bool>{false, true});
    CHECK(nx.visible == std::vector<bool>{true, false});
    for (std::size_t f = 2; f < 6; ++f) CHECK(s.shadows.passes[f].culled_nodes == 2);
    // The far distance is the far side of the scene's sphere from the light.
    CHECK(px.far == Approx(length(scene_bounds(mesh).center() - Vec3{500, 0, 0}) + scene_bounds(mesh).radius()));
    // At most four point lights cast: the seed's 3 x 8 tile atlas.
    const vmesh::Mesh floor = test::cube_on_floor();
    in = StreamInput{};
    in.mesh = &floor;
    // Five point casters: four punctual slots, so the fifth is not even shaded.
    for (int i = 0; i < 5; ++i) in.lights.push_back(light("point:0,2,0,5,shadow"));
    const ShadowPlan p = build_stream(in).shadows;
    CHECK(p.point_casters == 4);
    CHECK(p.passes.size() == 24);
    CHECK(p.passes.back().tile == 23);  // row 7, column 2 of the 1536 x 4096 atlas
}

TEST_CASE("a long view gets cascades, each covering a depth slice, the nearest finer", "[shadow][csm]") {
    const vmesh::Mesh mesh = test::long_scene();
    Camera cam;
    cam.target = {0, 0.5f, -6};
    cam.yaw_deg = 0;
    cam.pitch_deg = -15;
    cam.distance = 6;
    cam = fit_clip_planes(cam, mesh, 1.0f);
    const Stream s = stream_with(mesh, cam, {light("dir:0.5,-1,-0.3,2,shadow")});
    const ShadowPlan& p = s.shadows;
    const float ratio = cam.far / cam.near;
    INFO("near " << cam.near << " far " << cam.far);
    const int expected =
        std::min(kMaxCascades, static_cast<int>(std::ceil(std::log(ratio) / std::log(kCascadeDepthRatio))));
    CHECK(p.sun_cascades == expected);
    REQUIRE(p.sun_cascades >= 3);
    for (int c = 0; c < p.sun_cascades; ++c) {
        const ShadowPass& pass = p.passes[static_cast<std::size_t>(c)];
        CHECK(pass.cascade == c);
        CHECK(pass.split_near < pass.split_far);
        if (c > 0) CHECK(pass.split_near == p.passes[static_cast<std::size_t>(c) - 1].split_far);
        if (c > 0) CHECK(pass.texel_world > p.passes[static_cast<std::size_t>(c) - 1].texel_world);
    }
    CHECK(p.passes.front().split_near == Approx(cam.near));
    // The scene-wide box would have texels of 2 * 1.05 * radius / 512; the nearest cascade's
    // (fitted to its slice in light space) are at least 5 times finer (8.4 measured).
    const float scene_texel = 2 * 1.05f * scene_bounds(mesh).radius() / 512;
    CHECK(p.passes.front().texel_world < scene_texel / 5);
    // The cube scene from its auto camera keeps the single scene-wide cascade.
    const vmesh::Mesh small = test::cube_on_floor();
    CHECK(stream_with(small, auto_camera(scene_bounds(small), 1.0f), default_lights()).shadows.sun_cascades == 1);
}

TEST_CASE("an explicit camera close to a small cube in a huge scene keeps the cube", "[camera][cull]") {
    const vmesh::Mesh mesh = test::far_cubes();
    Camera cam;  // yaw 30, pitch -20
    cam.target = scene_bounds(mesh).center();
    cam.distance = 3;
    const Camera c = fit_clip_planes(cam, mesh, 1.0f);
    // The cube's nearest corner lies at view depth 3 - (|f.x| + |f.y| + |f.z|) / 2.
    const Vec3 eye = eye_position(c);
    const Vec3 f = normalize(c.target - eye);
    CHECK(c.near <= 3.0f - (std::abs(f.x) + std::abs(f.y) + std::abs(f.z)) / 2);
    CHECK(c.near > 1.0f);  // not needlessly tiny: the whole depth range stays usable
    // Every corner of every box in front of the camera lies inside [near, far].
    const Vec3 fwd = f;
    for (const vmesh::Node& n : mesh.nodes)
        for (int k = 0; k < 8; ++k) {
            const Vec3 p{(k & 1) ? n.aabb_max[0] : n.aabb_min[0], (k & 2) ? n.aabb_max[1] : n.aabb_min[1],
                         (k & 4) ? n.aabb_max[2] : n.aabb_min[2]};
            const float d = dot(p - eye, fwd);
            if (d > 0) CHECK(d <= c.far);
        }
    const Stream s = stream_with(mesh, c, {});
    CHECK(dump(s, mesh).find("DRAW_PBR node=0 name=\"Small\"") != std::string::npos);
    // The eye inside a box: near falls to its floor, far * kMinNearOverFar.
    Camera inside = cam;
    inside.distance = 0.2f;
    const Camera ci = fit_clip_planes(inside, mesh, 1.0f);
    CHECK(ci.near == Approx(ci.far * kMinNearOverFar));
}

TEST_CASE("extreme lights and scenes give finite shadow cameras", "[shadow]") {
    // A light inside the caster, on a face, straight down or up (look_at's up switches), a 1 mm
    // and a 10 km scene, a camera whose far plane is at its near plane.
    for (const vmesh::Mesh& mesh : {test::cube_on_floor(), test::far_cubes()}) {
        for (const float scale : {1e-3f, 1.0f, 1e4f}) {
            vmesh::Mesh m = mesh;
            for (vmesh::Node& n : m.nodes)
                for (int a = 0; a < 3; ++a) {
                    n.aabb_min[static_cast<std::size_t>(a)] *= scale;
                    n.aabb_max[static_cast<std::size_t>(a)] *= scale;
                }
            Camera cam = auto_camera(scene_bounds(m), 1.0f);
            Camera flat = cam;
            flat.far = flat.near;
            for (const Camera& c : {cam, flat}) {
                const Stream s = stream_with(
                    m, c,
                    {light("dir:0,-1,0,2,shadow"), light("point:0,0.5,0,5,shadow"), light("point:0,1,0,5,shadow"),
                     light("spot:0,3,0,0,1,0,8,15,20,shadow"), light("rect:0,0,0,0.5,0,0,0,0,0.5,4,shadow")});
                CHECK(s.shadows.passes.size() == 1 + 6 + 6 + 1 + 1);
                for (const ShadowPass& p : s.shadows.passes) {
                    for (const float v : p.view_projection) REQUIRE(std::isfinite(v));
                    CHECK(p.near > 0);
                    CHECK(p.far > p.near);
                    CHECK(p.texel_world > 0);
                }
            }
        }
    }
}
