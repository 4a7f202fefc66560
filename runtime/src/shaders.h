// Private: the GLSL ES 3.00 texts the variant generator assembles (shaders_*.cpp).
#pragma once

#include <array>
#include <cstddef>

namespace verve::runtime::detail {

// The string literals `parts` joined at compile time, NUL-terminated: a GLSL snippet written once
// and spliced into several stages.
template <std::size_t... N>
constexpr std::array<char, (N + ...) - sizeof...(N) + 1> join_glsl(const char (&... parts)[N]) {
    std::array<char, (N + ...) - sizeof...(N) + 1> out{};
    std::size_t at = 0;
    (
        [&] {
            for (std::size_t i = 0; i + 1 < N; ++i) out[at++] = parts[i];
        }(),
        ...);
    return out;
}

extern const char* const kVertexShader;           // shared vertex stage
extern const char* const kPbrFragment;            // Cook-Torrance + IBL + lights
extern const char* const kShadowFragment;         // depth only
extern const char* const kPickFragment;           // node id
extern const char* const kPointDistanceFragment;  // packed distance to a point light
extern const char* const kPrepassFragment;        // normal + packed linear depth
extern const char* const kBackgroundVertex;       // full-screen triangle
extern const char* const kBackgroundFragment;

}  // namespace verve::runtime::detail
