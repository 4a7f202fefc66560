// The shadow passes of one frame (pure, no GL): which lights cast, the camera of each depth pass,
// its tile in a shadow atlas and the nodes it culls. The renderer draws exactly these passes and
// `vpreview --stream` prints them (SHADOW_PASS lines).
//
// Atlases (WebGL2-level: no cube depth textures, no sampler arrays indexed at run time):
// * the depth atlas: one DEPTH_COMPONENT24 texture of square tiles of FrameOptions::
//   shadow_map_size (smaller when the atlas would pass 8192 on a side), ceil(sqrt(n)) columns,
//   holding the directional light's cascades, then one tile per other casting directional, spot
//   or rect light; sampled with hardware compare and 3x3 PCF clamped inside each tile;
// * the point atlas (the seed's omnidirectional shadow): RGBA8, 3 columns of 512^2 tiles, two rows
//   per casting point light (1536 x 1024 per caster, 1536 x 4096 at the maximum of 4), faces +x,
//   -x, +y, -y, +z, -z in row-major order; each texel holds the linear distance to the light over
//   the pass's far distance, packed in four 8-bit channels.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/runtime/camera.h"
#include "verve/runtime/lights.h"
#include "verve/runtime/math.h"

namespace verve::runtime {

// Where the PBR shader puts each light: the first directional light is the sun (cascaded
// shadows), the last rect light the area light, the next kMaxPunctualLights others (point, spot,
// further directional) the punctual slots in order; the rest are not shaded.
struct LightSlots {
    int sun = -1;               // light index, -1: none
    int rect = -1;              // light index, -1: none
    std::vector<int> punctual;  // light index per slot, at most kMaxPunctualLights
};
LightSlots light_slots(const std::vector<Light>& lights);

inline constexpr int kMaxCascades = 4;
inline constexpr int kMaxPointCasters = 4;  // the seed's 3 x 8 tile atlas
inline constexpr std::uint32_t kPointTileSize = 512;
// A cascade covers at most this ratio of far to near view depth: a frustum of far / near <= 8
// inside the scene gets one cascade (the scene-wide box), longer ones ceil(log8(far / near)), at
// most kMaxCascades.
inline constexpr float kCascadeDepthRatio = 8.0f;
// Weight of the logarithmic split in the practical split scheme (Zhang et al. 2006, PSSM):
// d_i = lambda * n * (f / n)^(i / N) + (1 - lambda) * (n + (f - n) * i / N).
inline constexpr float kCascadeLambda = 0.75f;

struct ShadowPass {
    std::uint32_t light = 0;  // index into the frame's lights
    LightKind kind = LightKind::Directional;
    int cascade = -1;  // the sun: 0 .. cascade_count - 1; others -1
    int cascade_count = 0;
    int face = -1;           // point: 0..5 = +x, -x, +y, -y, +z, -z; others -1
    std::uint32_t tile = 0;  // in the depth atlas, or (point) in the point atlas
    Mat4 view_projection = identity();
    Vec3 eye{};                           // point, spot, rect: the light's position
    float near = 0, far = 0;              // the pass camera's clip planes; point: far normalises distances
    float split_near = 0, split_far = 0;  // cascade: the camera view depths it serves
    float texel_world = 0;                // world size of one texel (orthographic; perspective: at distance 1)
    std::vector<bool> visible;            // per node: drawn in this pass
    std::uint32_t culled_nodes = 0;
    std::uint32_t draws = 0;  // opaque and masked submeshes of the visible nodes
};

struct ShadowPlan {
    // The sun's cascades first, then the other depth passes in light order, then the point faces.
    std::vector<ShadowPass> passes;
    std::uint32_t depth_tiles = 0, depth_columns = 0, depth_tile_size = 0;
    std::uint32_t point_casters = 0;
    LightSlots slots;
    // Per punctual slot: its depth tile (-1 none), its point caster (-1 none).
    std::array<int, 4> slot_tile{-1, -1, -1, -1}, slot_point{-1, -1, -1, -1};
    int sun_cascades = 0;  // the sun's cascades are depth tiles 0 .. sun_cascades - 1
    int rect_tile = -1;
    std::size_t casters() const;  // lights with at least one pass
};

struct ShadowPlanInput {
    const vmesh::Mesh* mesh = nullptr;  // required, not owned
    std::vector<Light> lights;
    std::optional<Camera> camera;  // none: the sun gets one scene-wide cascade
    float aspect = 1;
    std::uint32_t tile_size = 1024;   // FrameOptions::shadow_map_size
    int max_cascades = kMaxCascades;  // 1..kMaxCascades (1: always the scene-wide box)
    bool cull = true;
};

// Casting lights (shadow_casters) that the shader shades get passes: the sun its cascades,
// another directional light one scene-wide orthographic tile, a spot light a perspective tile
// (fov = 2 x outer angle, aspect 1, far = range or the far side of the scene's bounding sphere,
// near = far / 1000, at least 0.05), a rect light a perspective tile from its centre along its
// normal (fov 120 degrees, far and near as the spot's), a point light six 90-degree faces (the
// first kMaxPointCasters point casters; further ones cast nothing). Pure, thread-safe.
ShadowPlan plan_shadows(const ShadowPlanInput& input);

// The six faces' view directions and up vectors (as look_at takes them), shared by the passes
// and the shader's face selection.
struct CubeFace {
    Vec3 forward, up;
};
const std::array<CubeFace, 6>& cube_faces();

}  // namespace verve::runtime
