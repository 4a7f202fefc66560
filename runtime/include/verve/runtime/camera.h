// The preview camera: an orbit around a target, and its automatic framing of a scene.
#pragma once

#include <array>
#include <cstdint>

#include "verve/formats/vmesh.h"
#include "verve/runtime/math.h"

namespace verve::runtime {

// Orbit camera. yaw and pitch in degrees (yaw 0 looks down -z, i.e. from +z; pitch < 0 looks
// down on the target from above), distance in model units from `target`.
struct Camera {
    Vec3 target{};
    float yaw_deg = 30.0f;
    float pitch_deg = -20.0f;
    float distance = 3.0f;
    float fovy_deg = 45.0f;
    float near = 0.05f;  // clip planes, model units
    float far = 100.0f;
};

// World-space bounds of a mesh: the union of its node boxes (min > max when it has no node).
struct Bounds {
    Vec3 min{1e30f, 1e30f, 1e30f};
    Vec3 max{-1e30f, -1e30f, -1e30f};
    bool empty() const { return min.x > max.x; }
    Vec3 center() const { return (min + max) * 0.5f; }
    float radius() const { return length(max - min) * 0.5f; }
};
Bounds scene_bounds(const vmesh::Mesh& mesh);

// `--camera auto`: the whole bounding sphere in view at the given aspect (width / height),
// looking slightly down (pitch -20 degrees, yaw 30), clip planes around the sphere.
Camera auto_camera(const Bounds& bounds, float aspect);

// Clip planes of an explicit camera, chosen so that nothing in front of the camera inside the
// scene is lost: far = the largest view depth of any node box corner (+1%), near = the smallest
// view depth of any node box's part inside the view's four side planes (-1%; exact, by a small
// linear program per box), but at least far * kMinNearOverFar (the eye inside a box asks for
// near = 0; at 1e-5 a 24-bit depth buffer still resolves about 0.6% of the distance at the far
// plane). An empty scene keeps the camera's planes.
inline constexpr float kMinNearOverFar = 1e-5f;
// The largest view depth of any node box corner (0 when none lies in front of the camera).
float farthest_view_depth(const Camera& camera, const vmesh::Mesh& mesh);
Camera fit_clip_planes(const Camera& camera, const vmesh::Mesh& mesh, float aspect);

// The same camera turned by `yaw_deg` more (turntables).
Camera rotated(const Camera& camera, float yaw_deg);

Vec3 eye_position(const Camera& camera);
Mat4 view_matrix(const Camera& camera);
Mat4 projection_matrix(const Camera& camera, float aspect);

}  // namespace verve::runtime
