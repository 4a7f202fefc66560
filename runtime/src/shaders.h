// Private: the GLSL ES 3.00 texts the variant generator assembles: runtime/shaders/*.glsl,
// embedded at build time by runtime/cmake/embed_glsl.cmake (<build>/runtime/glsl_sources.cpp).
#pragma once

namespace verve::runtime::detail {

extern const char* const kVertexShader;           // shared vertex stage
extern const char* const kPbrFragment;            // Cook-Torrance + IBL + lights
extern const char* const kShadowFragment;         // depth only
extern const char* const kPickFragment;           // node id
extern const char* const kPointDistanceFragment;  // packed distance to a point light
extern const char* const kPrepassFragment;        // normal + packed linear depth
extern const char* const kBackgroundVertex;       // full-screen triangle
extern const char* const kBackgroundFragment;

}  // namespace verve::runtime::detail
