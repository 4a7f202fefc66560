// The baking test's independent recomputation of a model's world-space triangles, on
// reference_gltf.h's reader and matrices (no code shared with gl_asset_gen), so an error in the
// compiler's accessors or transforms cannot hide in both. Supports what the baking models use:
// TRS and matrix nodes, TRIANGLES, flat normals where a primitive has none.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reference_gltf.h"

namespace independent {

using reference::M4;

// One triangle corner in world space.
struct Corner {
    std::array<double, 3> p;
    std::array<double, 3> n;  // unit
};

struct Prim {
    std::string node_name;
    double det = 1;
    std::vector<Corner> corners;  // 3 per triangle, in the glTF's winding
};

// Every TRIANGLES primitive of every mesh node of the default scene, depth first.
inline std::vector<Prim> world_primitives(const reference::Gltf& g) {
    std::vector<Prim> out;
    const auto& scene = g.j["scenes"][g.j.value("scene", 0)];
    struct Item {
        int node;
        M4 world;
    };
    std::vector<Item> todo;
    for (auto it = scene["nodes"].rbegin(); it != scene["nodes"].rend(); ++it)
        todo.push_back({it->get<int>(), g.local(g.j["nodes"][it->get<int>()])});
    while (!todo.empty()) {
        const Item item = todo.back();
        todo.pop_back();
        const auto& node = g.j["nodes"][item.node];
        if (node.contains("children")) {
            const auto& ch = node["children"];
            for (auto it = ch.rbegin(); it != ch.rend(); ++it)
                todo.push_back({it->get<int>(), reference::mul(item.world, g.local(g.j["nodes"][it->get<int>()]))});
        }
        if (!node.contains("mesh")) continue;
        const auto& w = item.world;
        const double det = reference::det3(w);
        const M4 normal_matrix = reference::inverse_transpose(w);
        for (const auto& prim : g.j["meshes"][node["mesh"].get<int>()]["primitives"]) {
            if (prim.value("mode", 4) != 4) continue;
            Prim out_prim;
            // The compiler names a node after its mesh when the node has no name.
            out_prim.node_name = node.value("name", g.j["meshes"][node["mesh"].get<int>()].value("name", ""));
            out_prim.det = det;
            int pc = 0, nc = 0, ic = 0;
            const auto pos = g.read(prim["attributes"]["POSITION"], pc);
            std::vector<double> nrm;
            if (prim["attributes"].contains("NORMAL")) nrm = g.read(prim["attributes"]["NORMAL"], nc);
            std::vector<double> idx;
            if (prim.contains("indices")) {
                idx = g.read(prim["indices"], ic);
            } else {
                for (std::size_t k = 0; k < pos.size() / 3; ++k) idx.push_back(static_cast<double>(k));
            }
            auto world_p = [&](std::size_t v) {
                return reference::point(w, {pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]});
            };
            for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
                std::array<std::size_t, 3> v{static_cast<std::size_t>(idx[t]), static_cast<std::size_t>(idx[t + 1]),
                                             static_cast<std::size_t>(idx[t + 2])};
                std::array<std::array<double, 3>, 3> p{world_p(v[0]), world_p(v[1]), world_p(v[2])};
                std::array<double, 3> flat{};
                if (nrm.empty()) {  // flat normal of the world triangle, facing as the source did
                    const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
                    const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
                    flat = reference::unit(
                        {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
                    if (det < 0) flat = {-flat[0], -flat[1], -flat[2]};
                }
                for (int k = 0; k < 3; ++k) {
                    Corner corner;
                    corner.p = p[k];
                    if (nrm.empty()) {
                        corner.n = flat;
                    } else {
                        const double* s = &nrm[v[k] * 3];
                        corner.n = reference::unit(reference::vector(normal_matrix, {s[0], s[1], s[2]}));
                    }
                    out_prim.corners.push_back(corner);
                }
            }
            out.push_back(std::move(out_prim));
        }
    }
    return out;
}

}  // namespace independent
