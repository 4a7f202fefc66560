// Per-submesh shader variants (the seed's P9): one GLSL ES 3.00 program per distinct variant a
// scene uses. A variant is the vmesh variant bits of the submesh (pbr | normal_map | emissive |
// instanced | morph) plus the scene-wide features every program of one scene shares.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace verve::runtime {

// Scene-wide features, the same for every program of one frame.
struct SceneFeatures {
    bool shadow = false;        // the depth atlas (directional cascades, spot, rect): 3x3 PCF
    bool area_light = false;    // a rect light is present: the LTC tables are bound
    bool point_shadow = false;  // the point lights' distance atlas (shadow_plan.h): 3x3 PCF
    bool fog = false;           // FrameOptions::fog is not FogMode::None
};

struct ShaderSource {
    std::vector<std::string> defines;  // e.g. "HAS_NORMAL_MAP", in the order they are written
    std::string vertex;                // complete GLSL ES 3.00 sources ("#version 300 es" first)
    std::string fragment;
};

// The program of one variant. Sampler uniforms exist only for what the variant uses: without
// the normal_map bit the sources declare no u_normal_map (and no tangent attribute), without
// emissive no u_emissive_map, without morph no u_morph_atlas, without area_light no LTC tables.
// Base colour, metallic-roughness and occlusion maps are in every variant (a 1x1 white texture
// is bound where the submesh has none, as those maps are cheap and usually present).
ShaderSource pbr_shader(std::uint32_t variant_bits, const SceneFeatures& features);

// Depth-only program of the shadow pass (instanced and morph bits honoured, others ignored).
ShaderSource shadow_shader(std::uint32_t variant_bits);

// Program of a point light's distance pass: linear distance to the light over its far distance,
// packed in RGBA8 (shadow_plan.h's point atlas).
ShaderSource point_distance_shader(std::uint32_t variant_bits);

// Program of the depth + normal prepass: colour 0 the world normal * 0.5 + 0.5, colour 1 the
// linear view depth over the far plane packed in RGBA8.
ShaderSource prepass_shader(std::uint32_t variant_bits);

// Program of the picking pass: writes the node index + 1 as an RGBA8 colour.
ShaderSource pick_shader(std::uint32_t variant_bits);

// Full-screen background: the environment's level-0 cube seen through the camera.
ShaderSource background_shader();

// Fixed attribute locations shared by every program.
enum AttributeLocation : std::uint32_t {
    kLocPosition = 0,
    kLocNormal = 1,
    kLocTangent = 2,
    kLocUv0 = 3,
    kLocUv1 = 4,
    kLocColor = 5,
    kLocInstance0 = 6,  // 6..9: the four columns of the instance matrix (divisor 1)
};

inline constexpr int kMaxPunctualLights = 4;   // point and spot lights per frame
inline constexpr int kMaxMorphInfluences = 8;  // active morph targets per draw

}  // namespace verve::runtime
