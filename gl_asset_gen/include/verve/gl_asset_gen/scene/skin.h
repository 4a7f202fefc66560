// Skins and animations: vmesh stores neither. A skinned mesh is baked in the pose a glTF viewer
// shows when no animation plays, and animations are reported as ignored.
//
// Rest-pose linear blend skinning (glTF 2.0 section 3.7.3): for vertex v with joints j_k and
// weights w_k (every JOINTS_n / WEIGHTS_n pair),
//   S_v = sum_k w_k * J[j_k],   J[j] = world(skin.joints[j]) * inverseBindMatrices[j]
// with world() the joint node's global matrix (its ancestors composed down to it, in double).
// The mesh node's own transform is ignored, as the spec says: the skinned vertices are already in
// world space. Then, with A the linear 3x3 part of S_v and cof(A) = det(A) A^-T:
//   position' = S_v p
//   normal'   = normalize(sign(det A) cof(A) n)   (the inverse-transpose, defined when det A = 0)
//   tangent'  = (normalize(A t.xyz), t.w * sign(det A))
//   morph deltas: POSITION and TANGENT A d, NORMAL A^-T d (not renormalised; cof(A) when A is
//   singular), so a morph atlas built later stays exact (LBS is linear in the position).
// Weights that do not sum to 1 are divided by their sum (as three.js does for float weights); a
// vertex whose weights sum to 0 takes joint JOINTS_0.x with weight 1.
//
// How it is applied: on a copy of the document (only made when the chosen scene has a skinned
// node), each skinned node loses its mesh and skin, and a new root node (its name, weights and
// extensions, identity transform) takes a new mesh whose POSITION, NORMAL, TANGENT and morph
// delta accessors hold the skinned floats and whose JOINTS_n / WEIGHTS_n are gone. Nodes with the
// same mesh and skin share one baked mesh. Everything downstream sees a plain glTF. The new roots
// are appended to the scene after its own roots, in node order.
//
// Diagnostics: SkinBaked (warning; an error with --strict) per skinned node at /nodes/N/skin;
// AnimationIgnored (warning; an error with --strict) per animation at /animations/N.
// Errors: UNRESOLVED_REFERENCE (a skin or joint index), ACCESSOR_JOINTS_INDEX_OOB (a joint index
// with a non-zero weight past skin.joints), InvalidInverseBindMatrices (not MAT4, fewer than the
// joints, or non-finite), MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT, accessor errors (accessors.h).
// Warning: SkinWithoutJoints (a primitive of a skinned mesh without JOINTS_0 / WEIGHTS_0: its
// vertices are kept as they are).
#pragma once

#include <optional>

#include "verve/diag/diagnostics.h"
#include "verve/gl_asset_gen/document.h"
#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

// AnimationIgnored for every animation of `doc` (errors when options.strict).
void report_ignored_animations(const Document& doc, const Options& options, diag::Reporter& reporter);

// A copy of `doc` with every skinned node of the chosen scene baked (see the file comment), or
// nullopt when there is none or after an error (reporter.has_errors() tells them apart).
// Contract: `doc` has passed validate() without errors.
std::optional<Document> bake_skins(const Document& doc, const Options& options, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
