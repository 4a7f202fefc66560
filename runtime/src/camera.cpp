#include "verve/runtime/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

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
        b.min = {std::min(b.min.x, n.aabb_min[0]), std::min(b.min.y, n.aabb_min[1]), std::min(b.min.z, n.aabb_min[2])};
        b.max = {std::max(b.max.x, n.aabb_max[0]), std::max(b.max.y, n.aabb_max[1]), std::max(b.max.z, n.aabb_max[2])};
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

namespace {

// The smallest view depth over a box's part inside the pyramid of the frustum's four side planes
// (which meet at the eye and hold only points in front of it), or nullopt when that part is
// empty: a linear program in three variables, solved by visiting the vertices of the region
// (every feasible intersection of three of its ten planes).
std::optional<float> nearest_depth_in_view(const Frustum& f, Vec3 lo, Vec3 hi, Vec3 eye, Vec3 forward) {
    std::array<std::array<float, 4>, 10> planes{};  // a x + b y + c z + d >= 0 inside
    planes[0] = {1, 0, 0, -lo.x};
    planes[1] = {-1, 0, 0, hi.x};
    planes[2] = {0, 1, 0, -lo.y};
    planes[3] = {0, -1, 0, hi.y};
    planes[4] = {0, 0, 1, -lo.z};
    planes[5] = {0, 0, -1, hi.z};
    for (int k = 0; k < 4; ++k) {
        const auto& p = f.planes[static_cast<std::size_t>(k)];
        const float n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        planes[static_cast<std::size_t>(6 + k)] = {p[0] / n, p[1] / n, p[2] / n, p[3] / n};
    }
    const float scale = std::max({length(hi - lo), length(eye - lo), 1e-3f});
    std::optional<float> best;
    for (std::size_t a = 0; a < 10; ++a)
        for (std::size_t b = a + 1; b < 10; ++b)
            for (std::size_t c = b + 1; c < 10; ++c) {
                const Vec3 na{planes[a][0], planes[a][1], planes[a][2]};
                const Vec3 nb{planes[b][0], planes[b][1], planes[b][2]};
                const Vec3 nc{planes[c][0], planes[c][1], planes[c][2]};
                const float det = dot(na, cross(nb, nc));
                if (std::abs(det) < 1e-6f) continue;
                // n_i . p = -d_i for the three planes (Cramer's rule as cross products).
                const Vec3 p =
                    (cross(nb, nc) * -planes[a][3] + cross(nc, na) * -planes[b][3] + cross(na, nb) * -planes[c][3]) *
                    (1.0f / det);
                bool inside = true;
                for (const auto& q : planes)
                    if (q[0] * p.x + q[1] * p.y + q[2] * p.z + q[3] < -1e-5f * scale) {
                        inside = false;
                        break;
                    }
                if (!inside) continue;
                const float d = dot(p - eye, forward);
                if (!best || d < *best) best = d;
            }
    return best;
}

}  // namespace

float farthest_view_depth(const Camera& camera, const vmesh::Mesh& mesh) {
    const Vec3 eye = eye_position(camera);
    const Vec3 forward = normalize(camera.target - eye);
    float far = 0;
    for (const vmesh::Node& n : mesh.nodes) {
        if (n.submesh_count == 0) continue;
        // The view depth is linear in the point: its largest over a box is at a corner.
        for (int k = 0; k < 8; ++k) {
            const Vec3 p{(k & 1) ? n.aabb_max[0] : n.aabb_min[0], (k & 2) ? n.aabb_max[1] : n.aabb_min[1],
                         (k & 4) ? n.aabb_max[2] : n.aabb_min[2]};
            far = std::max(far, dot(p - eye, forward));
        }
    }
    return far;
}

Camera fit_clip_planes(const Camera& camera, const vmesh::Mesh& mesh, float aspect) {
    Camera c = camera;
    const Vec3 eye = eye_position(c);
    const Vec3 forward = normalize(c.target - eye);
    float far = farthest_view_depth(c, mesh);
    if (far <= 0) return c;  // empty, or everything behind the camera: nothing to keep
    far *= 1.01f;
    const float floor = far * kMinNearOverFar;
    c.near = floor;
    c.far = far;
    // The nearest point of any box that the view's side planes hold.
    const Frustum frustum = frustum_from_matrix(multiply(projection_matrix(c, aspect), view_matrix(c)));
    float near = far;
    for (const vmesh::Node& n : mesh.nodes) {
        if (n.submesh_count == 0) continue;
        const auto d = nearest_depth_in_view(frustum, {n.aabb_min[0], n.aabb_min[1], n.aabb_min[2]},
                                             {n.aabb_max[0], n.aabb_max[1], n.aabb_max[2]}, eye, forward);
        if (d) near = std::min(near, *d);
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
