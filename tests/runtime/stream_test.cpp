// The draw-command stream: the must-show cases of issue 8 and the stream-order rule.
#include <catch2/catch.hpp>

#include "test_scenes.h"
#include "verve/runtime/camera.h"
#include "verve/runtime/draw_stream.h"

using namespace verve;
using namespace verve::runtime;

namespace {

Stream stream_for(const vmesh::Mesh& mesh, const Camera& camera, bool cull = true) {
    StreamInput in;
    in.mesh = &mesh;
    in.view_projection = multiply(projection_matrix(camera, 1.0f), view_matrix(camera));
    in.lights = default_lights();
    in.ibl_levels = 5;
    in.cull = cull;
    return build_stream(in);
}

Stream auto_stream(const vmesh::Mesh& mesh) {
    return stream_for(mesh, auto_camera(scene_bounds(mesh), 1.0f));
}

}  // namespace

TEST_CASE("mixed materials: two SET_PIPELINE, each followed by SET_LIGHTS and BIND_IBL", "[stream]") {
    const vmesh::Mesh mesh = test::mixed_materials();
    const Stream s = auto_stream(mesh);
    CHECK(count(s, Op::SetPipeline) == 2);
    CHECK(s.programs.size() == 2);
    for (std::size_t i = 0; i < s.commands.size(); ++i) {
        if (s.commands[i].op != Op::SetPipeline) continue;
        REQUIRE(i + 2 < s.commands.size());
        CHECK(s.commands[i + 1].op == Op::SetLights);
        CHECK(s.commands[i + 2].op == Op::BindIbl);
    }
    CHECK(count(s, Op::DrawPbr) == 2);
    const std::string text = dump(s, mesh);
    CHECK(text ==
          "SHADOW_PASS light=0 kind=directional cascade=0/1 tile=0 culled=0 draws=2\n"
          "SET_PIPELINE program=0 variant=pbr\n"
          "SET_LIGHTS count=1 kinds=directional shadow=1 area=0\n"
          "BIND_IBL levels=5\n"
          "DRAW_PBR node=1 name=\"BaseOnly\" submesh=1 indices=36\n"
          "SET_PIPELINE program=1 variant=pbr|normal_map|emissive\n"
          "SET_LIGHTS count=1 kinds=directional shadow=1 area=0\n"
          "BIND_IBL levels=5\n"
          "DRAW_PBR node=0 name=\"FullPbr\" submesh=0 indices=36\n");
}

TEST_CASE("draws are grouped by variant: one SET_PIPELINE per distinct variant", "[stream]") {
    vmesh::Mesh mesh = test::mixed_materials();
    // Four submeshes alternating two variants still give two pipelines.
    const vmesh::Submesh full = mesh.submeshes[0], plain = mesh.submeshes[1];
    mesh.submeshes = {full, plain, full, plain};
    mesh.submeshes[1].node = mesh.submeshes[2].node = 0;
    mesh.submeshes[3].node = 1;
    mesh.nodes[0].first_submesh = 0;
    mesh.nodes[0].submesh_count = 3;
    mesh.nodes[1].first_submesh = 3;
    mesh.nodes[1].submesh_count = 1;
    REQUIRE(vmesh::validate(mesh).ok());
    const Stream s = auto_stream(mesh);
    CHECK(count(s, Op::SetPipeline) == 2);
    CHECK(count(s, Op::SetLights) == 2);
    CHECK(count(s, Op::BindIbl) == 2);
    std::uint32_t current = 0;
    std::vector<std::uint32_t> seen;
    for (const Command& c : s.commands) {
        if (c.op == Op::SetPipeline) {
            current = c.variant_bits;
            CHECK(std::find(seen.begin(), seen.end(), current) == seen.end());
            seen.push_back(current);
        }
        if (c.op == Op::DrawPbr) CHECK(c.variant_bits == current);
    }
}

TEST_CASE("a node outside the frustum emits no draw", "[stream][cull]") {
    const vmesh::Mesh mesh = test::near_and_far();
    Camera cam;
    cam.distance = 4;
    const Stream culled = stream_for(mesh, cam);
    CHECK(culled.culled_nodes == 1);
    REQUIRE(count(culled, Op::DrawPbr) == 1);
    for (const Command& c : culled.commands)
        if (c.op == Op::DrawPbr) CHECK(c.node == 0);
    CHECK(dump(culled, mesh).find("Far") == std::string::npos);
    // Without culling both are drawn; with a camera looking at the far cube only it is.
    CHECK(count(stream_for(mesh, cam, false), Op::DrawPbr) == 2);
    Camera far_cam = cam;
    far_cam.target = {1000, 0, 0};
    const Stream other = stream_for(mesh, far_cam);
    REQUIRE(count(other, Op::DrawPbr) == 1);
    for (const Command& c : other.commands)
        if (c.op == Op::DrawPbr) CHECK(c.node == 1);
}

TEST_CASE("a fully culled scene emits no pipeline at all", "[stream][cull]") {
    const vmesh::Mesh mesh = test::near_and_far();
    Camera cam;
    cam.target = {0, 500, 0};
    cam.pitch_deg = -89;  // looking straight down at empty space above... nothing in view
    cam.distance = 1;
    cam.far = 10;
    const Stream s = stream_for(mesh, cam);
    CHECK(s.commands.empty());
    CHECK(s.culled_nodes == 2);
}

TEST_CASE("16x16 instanced grid: one instanced draw of 256 instances", "[stream][instancing]") {
    const vmesh::Mesh mesh = test::instanced_grid();
    REQUIRE(vmesh::validate(mesh).ok());
    const Stream s = auto_stream(mesh);
    CHECK(count(s, Op::DrawPbr) == 0);
    REQUIRE(count(s, Op::DrawPbrInstanced) == 1);
    const auto it = std::find_if(s.commands.begin(), s.commands.end(),
                                 [](const Command& c) { return c.op == Op::DrawPbrInstanced; });
    CHECK(it->instance_count == 256);
    CHECK(it->first_instance == 0);
    CHECK((it->variant_bits & vmesh::kVariantInstanced) != 0);
    CHECK(dump(s, mesh).find("DRAW_PBR_INSTANCED node=0 name=\"Grid\" submesh=0 indices=36 instances=256\n") !=
          std::string::npos);
}

TEST_CASE("an area light sets the area feature and shows in SET_LIGHTS", "[stream]") {
    const vmesh::Mesh mesh = test::cube_on_floor();
    StreamInput in;
    in.mesh = &mesh;
    in.view_projection = identity();
    in.cull = false;
    Light rect;
    rect.kind = LightKind::Rect;
    in.lights = {rect};
    const Stream s = build_stream(in);
    CHECK(s.features.area_light);
    CHECK_FALSE(s.features.shadow);
    CHECK(dump(s, mesh).find("SET_LIGHTS count=1 kinds=rect shadow=0 area=1") != std::string::npos);
}

TEST_CASE("the stream is deterministic", "[stream]") {
    const vmesh::Mesh mesh = test::mixed_materials();
    CHECK(dump(auto_stream(mesh), mesh) == dump(auto_stream(mesh), mesh));
}

TEST_CASE("blended submeshes come after the opaque ones of their group, farthest first", "[stream]") {
    vmesh::Mesh mesh = test::near_and_far();
    // Three submeshes of one variant: blended near, opaque, blended far.
    vmesh::Material glass;
    glass.alpha_mode = vmesh::AlphaMode::Blend;
    mesh.materials.push_back(glass);
    mesh.submeshes[0].material = 1;
    vmesh::Submesh far_glass = mesh.submeshes[1];
    far_glass.material = 1;
    mesh.submeshes.push_back(far_glass);
    mesh.nodes[1].submesh_count = 2;
    REQUIRE(vmesh::validate(mesh).ok());
    StreamInput in;
    in.mesh = &mesh;
    in.cull = false;
    in.eye = {-10, 0, 0};
    const Stream s = build_stream(in);
    std::vector<std::uint32_t> order;
    for (const Command& c : s.commands)
        if (c.op == Op::DrawPbr) order.push_back(c.submesh);
    CHECK(order == std::vector<std::uint32_t>{1, 2, 0});
    CHECK(count(s, Op::SetPipeline) == 1);
}
