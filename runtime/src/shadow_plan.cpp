#include "verve/runtime/shadow_plan.h"

#include <algorithm>
#include <cmath>

#include "verve/runtime/cull.h"
#include "verve/runtime/shader_variant.h"

namespace verve::runtime {

namespace {

constexpr float kDeg = 3.14159265f / 180.0f;
constexpr float kRectShadowFovDeg = 120.0f;
constexpr std::uint32_t kMaxAtlasSide = 8192;

struct Sphere {
    Vec3 centre;
    float radius;
};

Sphere scene_sphere(const vmesh::Mesh& mesh) {
    const Bounds b = scene_bounds(mesh);
    return {b.empty() ? Vec3{} : b.center(), std::max(b.empty() ? 1.0f : b.radius(), 1e-3f)};
}

Vec3 up_for(Vec3 dir) {
    return std::abs(dir.y) > 0.99f ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
}

// An orthographic camera along `dir` around the sphere `s`, deep enough for the whole scene
// (casters outside the receivers' sphere still cast into it). Its box across is the sphere's
// square, or, given `fit` points (a cascade's frustum slice), their light-space bounds inside
// that square. With s = the scene's sphere (grown 5%): the scene-wide box, eye 2 r back, depth
// 0.5 r .. 3.5 r. `extent` receives the box's larger side.
Mat4 ortho_around(Vec3 dir, Sphere s, Sphere scene, const std::vector<Vec3>& fit, float& near, float& far,
                  float& extent) {
    const float reach = 1.05f * scene.radius;
    const float back = length(s.centre - scene.centre) + 2 * std::max(s.radius, reach);
    const Vec3 eye = s.centre - dir * back;
    const float scene_depth = dot(scene.centre - eye, dir);
    near = std::max(1e-3f * back, scene_depth - 1.5f * reach);
    far = std::max(scene_depth + 1.5f * reach, back + s.radius);
    const Mat4 view = look_at(eye, s.centre, up_for(dir));
    float l = -s.radius, r = s.radius, b = -s.radius, t = s.radius;
    if (!fit.empty()) {
        float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
        for (const Vec3& p : fit) {
            const auto q = transform(view, {p.x, p.y, p.z, 1});
            x0 = std::min(x0, q[0]);
            x1 = std::max(x1, q[0]);
            y0 = std::min(y0, q[1]);
            y1 = std::max(y1, q[1]);
        }
        const float margin = 0.025f * std::max(x1 - x0, y1 - y0);  // PCF taps at the edge
        l = std::max(l, x0 - margin);
        r = std::min(r, x1 + margin);
        b = std::max(b, y0 - margin);
        t = std::min(t, y1 + margin);
        if (!(l < r && b < t)) {  // the slice misses the scene's square: keep the square
            l = b = -s.radius;
            r = t = s.radius;
        }
    }
    extent = std::max(r - l, t - b);
    return multiply(orthographic(l, r, b, t, near, far), view);
}

// Far = the range, or the far side of the scene's sphere; near = far / 1000, at least 0.05.
void perspective_planes(Vec3 pos, float range, Sphere scene, float& near, float& far) {
    far = range > 0 ? range : length(scene.centre - pos) + scene.radius;
    near = std::max(0.05f, far / 1000.0f);
    far = std::max(far, 2 * near);
}

// The practical split (PSSM) of [n, f] into count slices; returns count + 1 depths.
std::vector<float> cascade_splits(float n, float f, int count) {
    std::vector<float> d(static_cast<std::size_t>(count) + 1);
    for (int i = 0; i <= count; ++i) {
        const float t = static_cast<float>(i) / static_cast<float>(count);
        d[static_cast<std::size_t>(i)] =
            kCascadeLambda * n * std::pow(f / n, t) + (1 - kCascadeLambda) * (n + (f - n) * t);
    }
    d.front() = n;
    d.back() = f;
    return d;
}

// The corners of the camera frustum between view depths a and b.
std::vector<Vec3> slice_corners(const Camera& cam, float aspect, float a, float b) {
    const Vec3 eye = eye_position(cam);
    const Mat4 v = view_matrix(cam);
    const Vec3 right{v[0], v[4], v[8]}, up{v[1], v[5], v[9]}, fwd{-v[2], -v[6], -v[10]};
    const float t = std::tan(cam.fovy_deg * kDeg / 2);
    std::vector<Vec3> corners(8);
    for (int k = 0; k < 8; ++k) {
        const float d = (k & 4) ? b : a;
        const float sx = (k & 1) ? 1.0f : -1.0f, sy = (k & 2) ? 1.0f : -1.0f;
        corners[static_cast<std::size_t>(k)] = eye + fwd * d + right * (sx * d * t * aspect) + up * (sy * d * t);
    }
    return corners;
}

// Their bounding sphere (centred on their mean).
Sphere bounding_sphere(const std::vector<Vec3>& points) {
    Vec3 mean{};
    for (const Vec3& p : points) mean = mean + p * (1.0f / static_cast<float>(points.size()));
    float r = 0;
    for (const Vec3& p : points) r = std::max(r, length(p - mean));
    return {mean, r};
}

void finish_pass(ShadowPass& p, const vmesh::Mesh& mesh, bool cull) {
    p.visible = visible_nodes(mesh, frustum_from_matrix(p.view_projection), cull, p.culled_nodes);
    for (const vmesh::Submesh& s : mesh.submeshes)
        if (s.node < p.visible.size() && p.visible[s.node] &&
            mesh.materials[s.material].alpha_mode != vmesh::AlphaMode::Blend)
            ++p.draws;
}

}  // namespace

LightSlots light_slots(const std::vector<Light>& lights) {
    LightSlots s;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        if (l.kind == LightKind::Directional && s.sun < 0) {
            s.sun = static_cast<int>(i);
        } else if (l.kind == LightKind::Rect) {
            s.rect = static_cast<int>(i);
        } else if (s.punctual.size() < static_cast<std::size_t>(kMaxPunctualLights)) {
            s.punctual.push_back(static_cast<int>(i));
        }
    }
    return s;
}

const std::array<CubeFace, 6>& cube_faces() {
    static const std::array<CubeFace, 6> faces{{{{1, 0, 0}, {0, -1, 0}},
                                                {{-1, 0, 0}, {0, -1, 0}},
                                                {{0, 1, 0}, {0, 0, 1}},
                                                {{0, -1, 0}, {0, 0, -1}},
                                                {{0, 0, 1}, {0, -1, 0}},
                                                {{0, 0, -1}, {0, -1, 0}}}};
    return faces;
}

std::size_t ShadowPlan::casters() const {
    std::vector<std::uint32_t> lights;
    for (const ShadowPass& p : passes)
        if (std::find(lights.begin(), lights.end(), p.light) == lights.end()) lights.push_back(p.light);
    return lights.size();
}

ShadowPlan plan_shadows(const ShadowPlanInput& in) {
    const vmesh::Mesh& mesh = *in.mesh;
    ShadowPlan plan;
    plan.slots = light_slots(in.lights);
    const std::vector<bool> casts = shadow_casters(in.lights);
    const Sphere scene = scene_sphere(mesh);
    std::vector<ShadowPass> depth, point;

    // The sun: cascades over the camera's view depths inside the scene.
    if (plan.slots.sun >= 0 && casts[static_cast<std::size_t>(plan.slots.sun)]) {
        const Light& sun = in.lights[static_cast<std::size_t>(plan.slots.sun)];
        float n = 0, f = 0;
        int count = 1;
        if (in.camera) {
            n = in.camera->near;
            f = std::min(in.camera->far, farthest_view_depth(*in.camera, mesh));
            if (f > n && n > 0 && f / n > kCascadeDepthRatio)
                count = std::min(std::clamp(in.max_cascades, 1, kMaxCascades),
                                 static_cast<int>(std::ceil(std::log(f / n) / std::log(kCascadeDepthRatio))));
        }
        const std::vector<float> splits = count > 1 ? cascade_splits(n, f, count) : std::vector<float>{n, f};
        for (int c = 0; c < count; ++c) {
            ShadowPass p;
            p.light = static_cast<std::uint32_t>(plan.slots.sun);
            p.kind = LightKind::Directional;
            p.cascade = c;
            p.cascade_count = count;
            p.split_near = splits[static_cast<std::size_t>(c)];
            p.split_far = splits[static_cast<std::size_t>(c) + 1];
            Sphere s = scene;
            std::vector<Vec3> fit;
            if (count > 1) {
                fit = slice_corners(*in.camera, in.aspect, p.split_near, p.split_far);
                s = bounding_sphere(fit);
                if (s.radius >= scene.radius) s = scene;  // a slice wider than the scene: the scene's box
            }
            s.radius *= 1.05f;
            float extent = 0;
            p.view_projection = ortho_around(sun.direction, s, scene, fit, p.near, p.far, extent);
            p.texel_world = extent;  // / tile size below
            depth.push_back(std::move(p));
        }
        plan.sun_cascades = count;
    }

    // The punctual slots, then the rect light.
    std::vector<int> order = plan.slots.punctual;
    if (plan.slots.rect >= 0) order.push_back(plan.slots.rect);
    for (std::size_t k = 0; k < order.size(); ++k) {
        const auto li = static_cast<std::size_t>(order[k]);
        if (!casts[li]) continue;
        const Light& l = in.lights[li];
        const bool is_slot = k < plan.slots.punctual.size();
        ShadowPass p;
        p.light = static_cast<std::uint32_t>(li);
        p.kind = l.kind;
        p.eye = l.position;
        if (l.kind == LightKind::Point) {
            if (plan.point_casters >= static_cast<std::uint32_t>(kMaxPointCasters)) continue;
            const std::uint32_t caster = plan.point_casters++;
            plan.slot_point[k] = static_cast<int>(caster);
            perspective_planes(l.position, l.range, scene, p.near, p.far);
            p.texel_world = 2.0f / static_cast<float>(kPointTileSize);
            for (int face = 0; face < 6; ++face) {
                ShadowPass q = p;
                q.face = face;
                q.tile = caster * 6 + static_cast<std::uint32_t>(face);
                const CubeFace& cf = cube_faces()[static_cast<std::size_t>(face)];
                q.view_projection = multiply(perspective(90 * kDeg, 1, q.near, q.far),
                                             look_at(l.position, l.position + cf.forward, cf.up));
                point.push_back(std::move(q));
            }
            continue;
        }
        if (l.kind == LightKind::Directional) {
            Sphere s = scene;
            s.radius *= 1.05f;
            float extent = 0;
            p.view_projection = ortho_around(l.direction, s, scene, {}, p.near, p.far, extent);
            p.texel_world = extent;  // / tile size below
        } else {
            const bool spot = l.kind == LightKind::Spot;
            const Vec3 axis = spot ? l.direction : normalize(cross(l.ex, l.ey));
            perspective_planes(l.position, spot ? l.range : 0.0f, scene, p.near, p.far);
            const float fov = spot ? std::min(2.0f * l.outer_deg, 170.0f) * kDeg : kRectShadowFovDeg * kDeg;
            p.view_projection =
                multiply(perspective(fov, 1.0f, p.near, p.far), look_at(l.position, l.position + axis, up_for(axis)));
            p.texel_world = 2 * std::tan(fov / 2);
        }
        const int tile = static_cast<int>(depth.size());
        if (is_slot)
            plan.slot_tile[k] = tile;
        else
            plan.rect_tile = tile;
        depth.push_back(std::move(p));
    }

    plan.depth_tiles = static_cast<std::uint32_t>(depth.size());
    if (plan.depth_tiles > 0) {
        plan.depth_columns = static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(plan.depth_tiles))));
        plan.depth_tile_size = std::min(in.tile_size, kMaxAtlasSide / plan.depth_columns);
    }
    for (std::size_t i = 0; i < depth.size(); ++i) {
        depth[i].tile = static_cast<std::uint32_t>(i);
        depth[i].texel_world /= static_cast<float>(plan.depth_tile_size);
    }
    for (ShadowPass& p : depth) finish_pass(p, mesh, in.cull);
    for (ShadowPass& p : point) finish_pass(p, mesh, in.cull);
    plan.passes = std::move(depth);
    plan.passes.insert(plan.passes.end(), std::make_move_iterator(point.begin()), std::make_move_iterator(point.end()));
    return plan;
}

}  // namespace verve::runtime
