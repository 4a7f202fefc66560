#include "verve/runtime/cull.h"

#include <cmath>

namespace verve::runtime {

Frustum frustum_from_matrix(const Mat4& m) {
    // Row r of the matrix is (m[r], m[4 + r], m[8 + r], m[12 + r]); the planes are row3 +- row0,
    // row3 +- row1, row3 +- row2 (Gribb and Hartmann 2001, section 2, OpenGL clip space).
    auto row = [&](int r) { return std::array<float, 4>{m[r], m[4 + r], m[8 + r], m[12 + r]}; };
    const auto r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    Frustum f;
    for (int i = 0; i < 4; ++i) {
        f.planes[0][i] = r3[i] + r0[i];
        f.planes[1][i] = r3[i] - r0[i];
        f.planes[2][i] = r3[i] + r1[i];
        f.planes[3][i] = r3[i] - r1[i];
        f.planes[4][i] = r3[i] + r2[i];
        f.planes[5][i] = r3[i] - r2[i];
    }
    return f;
}

bool box_visible(const Frustum& frustum, Vec3 lo, Vec3 hi) {
    for (const auto& p : frustum.planes) {
        // The box corner furthest along the plane normal (the p-vertex).
        const float x = p[0] >= 0 ? hi.x : lo.x;
        const float y = p[1] >= 0 ? hi.y : lo.y;
        const float z = p[2] >= 0 ? hi.z : lo.z;
        if (p[0] * x + p[1] * y + p[2] * z + p[3] < 0) return false;
    }
    return true;
}

std::vector<bool> visible_nodes(const vmesh::Mesh& mesh, const Frustum& frustum, bool cull, std::uint32_t& culled) {
    culled = 0;
    std::vector<bool> visible(mesh.nodes.size(), true);
    if (!cull) return visible;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
        const vmesh::Node& node = mesh.nodes[n];
        visible[n] = box_visible(frustum, {node.aabb_min[0], node.aabb_min[1], node.aabb_min[2]},
                                 {node.aabb_max[0], node.aabb_max[1], node.aabb_max[2]});
        if (!visible[n]) ++culled;
    }
    return visible;
}

}  // namespace verve::runtime
