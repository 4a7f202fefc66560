// The draw-command stream (the seed's wire format, as a data structure): the scene side builds
// it, the GL side replays it; swap the stream and the picture changes.
//
// Order rule: commands come in variant groups, in increasing variant bits; each group starts with
// SET_PIPELINE for its variant, followed by SET_LIGHTS and BIND_IBL (re-emitted after every
// pipeline switch, the stream-order rule), then the group's draws: opaque and masked submeshes in
// submesh order, then blended ones back to front (by node box centre from `eye`). One program
// per distinct variant used, so a variant appears in at most one SET_PIPELINE. Nodes outside the
// frustum emit nothing; an instanced submesh is one DRAW_PBR_INSTANCED for all its instances.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/runtime/lights.h"
#include "verve/runtime/math.h"
#include "verve/runtime/shader_variant.h"
#include "verve/runtime/shadow_plan.h"

namespace verve::runtime {

enum class Op : std::uint8_t { SetPipeline, SetLights, BindIbl, DrawPbr, DrawPbrInstanced };
// "SET_PIPELINE", "SET_LIGHTS", "BIND_IBL", "DRAW_PBR", "DRAW_PBR_INSTANCED".
const char* op_name(Op op);

struct Command {
    Op op = Op::DrawPbr;
    std::uint32_t variant_bits = 0;    // SET_PIPELINE: the variant; draws: their variant
    std::uint32_t program = 0;         // SET_PIPELINE: index into Stream::programs
    std::uint32_t node = 0;            // draws
    std::uint32_t submesh = 0;         // draws
    std::uint32_t index_count = 0;     // draws
    std::uint32_t first_instance = 0;  // DRAW_PBR_INSTANCED
    std::uint32_t instance_count = 0;  // DRAW_PBR_INSTANCED
};

struct Stream {
    std::vector<Command> commands;
    std::vector<std::uint32_t> programs;  // the distinct variant bits used, in stream order
    std::vector<Light> lights;            // what SET_LIGHTS sets
    SceneFeatures features;
    std::uint32_t ibl_levels = 0;    // what BIND_IBL binds (specular cube levels)
    std::uint32_t culled_nodes = 0;  // nodes dropped by frustum culling
    ShadowPlan shadows;              // the shadow passes replayed before the main pass
};

struct StreamInput {
    const vmesh::Mesh* mesh = nullptr;  // required, not owned
    Mat4 view_projection = identity();  // for culling
    Vec3 eye{};                         // camera position, for ordering blended draws
    std::vector<Light> lights;
    std::uint32_t ibl_levels = 0;
    bool cull = true;
    // For the shadow plan: the camera (cascades; none: one scene-wide cascade), its aspect, the
    // depth tile size (FrameOptions::shadow_map_size), and whether the frame has fog.
    std::optional<Camera> camera;
    float aspect = 1;
    std::uint32_t shadow_tile_size = 1024;
    int max_cascades = kMaxCascades;
    bool fog = false;
};

// Builds the stream (pure; thread-safe for distinct inputs).
Stream build_stream(const StreamInput& input);

// The shadow passes first, one line each, then one command per line, the name first, then
// key=value fields, e.g.
//   SHADOW_PASS light=0 kind=directional cascade=0/2 tile=0 culled=0 draws=2
//   SHADOW_PASS light=1 kind=spot tile=2 culled=1 draws=1
//   SHADOW_PASS light=2 kind=point face=+x tile=0 culled=0 draws=2   (six, one per face)
//   SET_PIPELINE program=0 variant=pbr|normal_map
//   SET_LIGHTS count=1 kinds=directional shadow=1 area=0   (shadow = lights casting)
//   BIND_IBL levels=6
//   DRAW_PBR node=0 name="Cube" submesh=0 indices=36
//   DRAW_PBR_INSTANCED node=1 name="Grid" submesh=1 indices=36 instances=256
// Deterministic; names are quoted with " and \ escaped.
std::string dump(const Stream& stream, const vmesh::Mesh& mesh);

// How many commands have this op.
std::size_t count(const Stream& stream, Op op);

}  // namespace verve::runtime
