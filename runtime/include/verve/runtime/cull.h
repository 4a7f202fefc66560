// Per-node frustum culling (the seed's src/core/gl/cull.zig): nodes whose world-space box lies
// fully outside the camera frustum are dropped before the draw-command stream is built.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "verve/formats/vmesh.h"

#include "verve/runtime/math.h"

namespace verve::runtime {

// Six planes (a, b, c, d) with a*x + b*y + c*z + d >= 0 inside, extracted from a
// view-projection matrix (Gribb and Hartmann, "Fast extraction of viewing frustum planes", 2001).
struct Frustum {
    std::array<std::array<float, 4>, 6> planes{};
};
Frustum frustum_from_matrix(const Mat4& view_projection);

// False only when the box is certainly outside: entirely on the negative side of one plane
// (the conservative p-vertex test; a box near a frustum corner may be kept though outside).
bool box_visible(const Frustum& frustum, Vec3 box_min, Vec3 box_max);

// Per node of `mesh`: whether its box may be inside `frustum` (all true without `cull`);
// `culled` receives how many are not. The main pass and every shadow pass cull by it.
std::vector<bool> visible_nodes(const vmesh::Mesh& mesh, const Frustum& frustum, bool cull, std::uint32_t& culled);

}  // namespace verve::runtime
