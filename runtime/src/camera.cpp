#include "verve/runtime/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "verve/runtime/cull.h"

namespace verve::runtime {

namespace {
float radians(float deg) {
    return deg * std::numbers::pi_v<float> / 180.0f;
}
}  // namespace

Bounds scene_bounds(const vmesh::Mesh& mesh) {
    Bounds b;
    for (const vmesh::Node& n : mesh.nodes) {
        if (n.submesh_count == 0) continue;
        b.min = {std::min(b.min.x, n.aabb_min[0]), std::min(b.min.y, n.aabb_min[1]),
                 std::min(b.min.z, n.aabb_min[2])};
        b.max = {std::max(b.max.x, n.aabb_max[0]), std::max(b.max.y, n.aabb_max[1]),
                 std::max(b.max.z, n.aabb_max[2])};
    }
    return b;
}

Camera auto_camera(const Bounds& bounds, float aspect) {
    Camera c;
    if (bounds.empty()) return c;
    c.target = bounds.center();
    const float radius = std::max(bounds.radius(), 1e-3f);
    // The sphere fits the narrower of the two fields of view, with a 10% margin.
    const float half_v = radians(c.fovy_deg) / 2;
    const float half_h = std::atan(std::tan(half_v) * aspect);
    const float half = std::min(half_v, half_h);
    c.distance = 1.1f * radius / std::sin(half);
    c.near = std::max(c.distance - 2 * radius, c.distance * 1e-3f);
    c.far = c.distance + 2 * radius;
    return c;
}

Camera fit_clip_planes(const Camera& camera, const vmesh::Mesh& mesh, float aspect) {
    Camera c = camera;
    const Vec3 eye = eye_position(c);
    const Vec3 forward = normalize(c.target - eye);
    // The view depth of a box's corners: linear in the point, so its extremes are corners.
    auto depth_range = [&](const vmesh::Node& n) {
        float lo = 1e30f, hi = -1e30f;
        for (int k = 0; k < 8; ++k) {
            const Vec3 p{(k & 1) ? n.aabb_max[0] : n.aabb_min[0], (k & 2) ? n.aabb_max[1] : n.aabb_min[1],
                         (k & 4) ? n.aabb_max[2] : n.aabb_min[2]};
            const float d = dot(p - eye, forward);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        return std::pair{lo, hi};
    };
    float far = 0;
    for (const vmesh::Node& n : mesh.nodes)
        if (n.submesh_count > 0) far = std::max(far, depth_range(n).second);
    if (far <= 0) return c;  // empty, or everything behind the camera: nothing to keep
    far *= 1.01f;
    const float floor = far * kMinNearOverFar;
    c.near = floor;
    c.far = far;
    // Only boxes the widest frustum (near at the floor) keeps can ask for a smaller near plane.
    const Frustum frustum = frustum_from_matrix(multiply(projection_matrix(c, aspect), view_matrix(c)));
    float near = far;
    for (const vmesh::Node& n : mesh.nodes) {
        if (n.submesh_count == 0) continue;
        if (!box_visible(frustum, {n.aabb_min[0], n.aabb_min[1], n.aabb_min[2]},
                         {n.aabb_max[0], n.aabb_max[1], n.aabb_max[2]}))
            continue;
        near = std::min(near, depth_range(n).first);
    }
    c.near = std::max(floor, 0.99f * near);
    return c;
}

Camera rotated(const Camera& camera, float yaw_deg) {
    Camera c = camera;
    c.yaw_deg += yaw_deg;
    return c;
}

Vec3 eye_position(const Camera& c) {
    const float yaw = radians(c.yaw_deg), pitch = radians(c.pitch_deg);
    // Pitch < 0 puts the eye above the target, looking down.
    const Vec3 offset{std::sin(yaw) * std::cos(pitch), -std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
    return c.target + offset * c.distance;
}

Mat4 view_matrix(const Camera& c) {
    return look_at(eye_position(c), c.target, {0, 1, 0});
}

Mat4 projection_matrix(const Camera& c, float aspect) {
    return perspective(radians(c.fovy_deg), aspect, c.near, c.far);
}

}  // namespace verve::runtime
