// Bake transforms (the math is in bake_transforms.h).
#include "verve/gl_asset_gen/scene/bake_transforms.h"

#include <cmath>
#include <functional>

#include "verve/math/vec3.h"

namespace verve::gl_asset_gen {
namespace {

using Vec3 = std::array<double, 3>;  // common/'s vec3.h gives its dot, cross, length
using math::cross;
using math::dot;
using math::length;

// Column c of the linear part.
Vec3 column(const Mat4& m, int c) {
    return {m[c * 4 + 0], m[c * 4 + 1], m[c * 4 + 2]};
}

// Any unit vector orthogonal to unit `n` (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
Vec3 orthogonal(const Vec3& n) {
    const double sign = std::copysign(1.0, n[2]);
    const double a = -1.0 / (sign + n[2]);
    const double b = n[0] * n[1] * a;
    return {1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]};
}

}  // namespace

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c) {
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    }
    return r;
}

Mat4 local_matrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        Mat4 m{};
        for (int i = 0; i < 16; ++i) m[i] = node.matrix[static_cast<std::size_t>(i)];
        return m;
    }
    double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
    if (node.translation.size() == 3)
        for (int i = 0; i < 3; ++i) t[i] = node.translation[static_cast<std::size_t>(i)];
    if (node.scale.size() == 3)
        for (int i = 0; i < 3; ++i) s[i] = node.scale[static_cast<std::size_t>(i)];
    if (node.rotation.size() == 4) {
        const double n = std::sqrt(node.rotation[0] * node.rotation[0] + node.rotation[1] * node.rotation[1] +
                                   node.rotation[2] * node.rotation[2] + node.rotation[3] * node.rotation[3]);
        if (n > 0 && std::isfinite(n))
            for (int i = 0; i < 4; ++i) q[i] = node.rotation[static_cast<std::size_t>(i)] / n;
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    // Rotation matrix of a unit quaternion, columns; then scaled per column (R * S).
    const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    Mat4 m{};
    for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row) m[c * 4 + row] = r[c * 3 + row] * s[c];
    }
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m[15] = 1;
    return m;
}

int chosen_scene(const tinygltf::Model& model) {
    if (model.defaultScene >= 0 && static_cast<std::size_t>(model.defaultScene) < model.scenes.size()) {
        return model.defaultScene;
    }
    return model.scenes.empty() ? -1 : 0;
}

std::vector<Placement> scene_placements(const tinygltf::Model& model) {
    std::vector<int> roots;
    const int scene = chosen_scene(model);
    if (scene >= 0) {
        roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
    } else {
        std::vector<bool> has_parent(model.nodes.size(), false);
        for (const auto& n : model.nodes) {
            for (int c : n.children) has_parent[static_cast<std::size_t>(c)] = true;
        }
        for (std::size_t i = 0; i < model.nodes.size(); ++i) {
            if (!has_parent[i]) roots.push_back(static_cast<int>(i));
        }
    }
    std::vector<Placement> out;
    // Iterative depth-first traversal: a deep hierarchy cannot overflow the stack.
    std::vector<Placement> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
        stack.push_back({*it, local_matrix(model.nodes[static_cast<std::size_t>(*it)])});
    }
    while (!stack.empty()) {
        Placement p = stack.back();
        stack.pop_back();
        out.push_back(p);
        const auto& children = model.nodes[static_cast<std::size_t>(p.node)].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) {
            stack.push_back({*it, multiply(p.world, local_matrix(model.nodes[static_cast<std::size_t>(*it)]))});
        }
    }
    return out;
}

BakeTransform make_bake_transform(const Mat4& world) {
    BakeTransform t;
    t.world = world;
    const Vec3 c0 = column(world, 0), c1 = column(world, 1), c2 = column(world, 2);
    t.det = dot(c0, cross(c1, c2));
    const double scale = length(c0) * length(c1) * length(c2);
    t.degenerate = !(std::abs(t.det) > 1e-12 * scale) || !std::isfinite(t.det);
    t.mirrored = t.det < 0;
    const double s = t.mirrored ? -1.0 : 1.0;
    // cof(M) = det(M) M^-T: its columns are c1 x c2, c2 x c0, c0 x c1.
    const Vec3 k0 = cross(c1, c2), k1 = cross(c2, c0), k2 = cross(c0, c1);
    for (int r = 0; r < 3; ++r) {
        t.normal[0 * 3 + r] = s * k0[r];
        t.normal[1 * 3 + r] = s * k1[r];
        t.normal[2 * 3 + r] = s * k2[r];
    }
    return t;
}

void bake(Geometry& g, const BakeTransform& t) {
    const Mat4& m = t.world;
    const std::size_t n = g.vertex_count;
    for (std::size_t v = 0; v < n; ++v) {
        float* p = &g.position[v * 3];
        const double x = p[0], y = p[1], z = p[2];
        for (int r = 0; r < 3; ++r) p[r] = static_cast<float>(m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]);
    }
    const auto& k = t.normal;
    Vec3 world_n{0, 0, 1};
    for (std::size_t v = 0; v < n; ++v) {
        if (!g.normal.empty()) {
            float* q = &g.normal[v * 3];
            const double x = q[0], y = q[1], z = q[2];
            Vec3 r{k[0] * x + k[3] * y + k[6] * z, k[1] * x + k[4] * y + k[7] * z, k[2] * x + k[5] * y + k[8] * z};
            const double len = length(r);
            world_n = (len > 0 && std::isfinite(len)) ? Vec3{r[0] / len, r[1] / len, r[2] / len} : Vec3{0, 0, 1};
            for (int i = 0; i < 3; ++i) q[i] = static_cast<float>(world_n[i]);
        }
        if (!g.tangent.empty()) {
            float* q = &g.tangent[v * 4];
            const double x = q[0], y = q[1], z = q[2];
            Vec3 r{m[0] * x + m[4] * y + m[8] * z, m[1] * x + m[5] * y + m[9] * z, m[2] * x + m[6] * y + m[10] * z};
            const double len = length(r);
            const Vec3 u =
                (len > 0 && std::isfinite(len)) ? Vec3{r[0] / len, r[1] / len, r[2] / len} : orthogonal(world_n);
            for (int i = 0; i < 3; ++i) q[i] = static_cast<float>(u[i]);
            q[3] = (q[3] < 0) != t.mirrored ? -1.0f : 1.0f;
        }
    }
    if (t.mirrored) {
        for (std::size_t i = 0; i + 2 < g.indices.size(); i += 3) std::swap(g.indices[i + 1], g.indices[i + 2]);
    }
}

}  // namespace verve::gl_asset_gen
