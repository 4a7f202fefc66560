// Tangents: MikkTSpace tangent generation, our own implementation of the published
// algorithm (M. Mikkelsen, "Simulation of Wrinkled Surfaces Revisited", MSc thesis, 2008, and his
// reference mikktspace.c, whose structure this follows step by step so results agree).
//
// Results match the reference run on the same unindexed triangles (what the npm `mikktspace`
// package and `gltf-transform tangents` do) with glTF's sign convention applied: glTF texture
// space has v pointing down the image, so the stored handedness is the reference's sign negated
// (bitangent = cross(normal, tangent.xyz) * w points up the image, where the normal map's +Y does).
//
// Finite, documented results for bad input: a corner of a degenerate triangle (two equal
// positions) copies the tangent of the same vertex in a good triangle; a corner no good triangle
// shares, or whose tangent sums to zero, gets a unit vector orthogonal to its normal (the
// reference would give (1, 0, 0) or a zero vector there); zero-area UV triangles join the group
// of whichever neighbour reaches them first, as in the reference.
#pragma once

#include <cstdint>
#include <vector>

#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

// Per-corner MikkTSpace tangents: 4 floats (xyz, w = +-1, glTF convention) for each entry of
// `indices` (3 per triangle), in order. `position` and `normal` hold 3 floats per vertex, `uv` 2.
// Contract: every index < vertex_count. No shared state: distinct calls may run concurrently.
std::vector<float> mikktspace_corner_tangents(const std::vector<float>& position, const std::vector<float>& normal,
                                              const std::vector<float>& uv, const std::vector<std::uint32_t>& indices);

// Fills g.tangent from MikkTSpace on `uv` (g.uv0 or g.uv1, the set the normal map samples),
// splitting vertices whose corners got different tangents. Contract: g.normal present.
void generate_tangents(Geometry& g, const std::vector<float>& uv);

}  // namespace verve::gl_asset_gen
