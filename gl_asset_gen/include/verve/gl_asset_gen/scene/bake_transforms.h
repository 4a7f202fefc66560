// Bake transforms: the node hierarchy composed and baked into the geometry (the seed's P8).
//
// Matrices are composed in double precision down the hierarchy (local = T * R * S, or the node's
// matrix) and applied per vertex in double, rounding to float32 once:
//   position' = M p + t            (M the linear 3x3 part, t the translation)
//   normal'   = normalize(s cof(M) n)        cof(M) = det(M) M^-T, s = sign(det M) (1 when 0)
//   tangent'  = (normalize(M t.xyz), s t.w)
// and every triangle's winding is reversed when det M < 0 so front faces stay counter-clockwise.
// The cofactor form equals the inverse-transpose up to the positive factor |det M| but is defined
// for singular matrices too: a zero-scale (degenerate) transform never produces NaN. A result of
// zero length (rank <= 1) falls back to +Z for normals and to a unit vector orthogonal to the
// normal for tangents; the caller warns about degenerate transforms (DegenerateTransform).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {

using Mat4 = std::array<double, 16>;  // column-major: element (row r, column c) is m[c * 4 + r]
inline constexpr Mat4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b);
// The node's local matrix: `matrix` when it has 16 entries, else T * R * S (the rotation
// quaternion normalised first; a zero quaternion counts as identity).
Mat4 local_matrix(const tinygltf::Node& node);

// A node reached from the scene, with its world matrix.
struct Placement {
    int node = 0;
    Mat4 world = kIdentity;
};

// The scene that is compiled: model.defaultScene, else scene 0; -1 when the asset has no scenes
// (then every node without a parent is a root, and the caller warns).
int chosen_scene(const tinygltf::Model& model);

// Every node of the chosen scene in depth-first order (scene roots in order, children in order),
// with world matrices. Contract: the hierarchy has passed validate() (indices in range, no loops).
std::vector<Placement> scene_placements(const tinygltf::Model& model);

struct BakeTransform {
    Mat4 world = kIdentity;
    std::array<double, 9> normal{};  // s * cof(M), column-major 3x3
    double det = 1;
    bool mirrored = false;    // det < 0
    bool degenerate = false;  // |det| <= 1e-12 * |c0| |c1| |c2| (a zero or near-zero scale)
};
BakeTransform make_bake_transform(const Mat4& world);

// Applies `t` to every stream of `g` and flips the winding when t.mirrored (see the file comment).
void bake(Geometry& g, const BakeTransform& t);

}  // namespace verve::gl_asset_gen
