// An independent, deliberately small glTF reader for the baking test: it shares no code with
// gl_asset_gen (nlohmann::json for the document, its own accessor reads, its own row-major double
// matrices), so an error in the compiler's accessors or transforms cannot hide in both.
// Supports what the baking models use: external .bin buffers, float and unsigned index
// accessors, byteStride, TRS and matrix nodes, TRIANGLES.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace independent {

using M4 = std::array<std::array<double, 4>, 4>;  // row-major: m[row][col]

inline M4 identity() {
    M4 m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1;
    return m;
}
inline M4 mul(const M4& a, const M4& b) {
    M4 r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

struct Gltf {
    nlohmann::json j;
    std::vector<std::vector<std::uint8_t>> buffers;

    explicit Gltf(const std::filesystem::path& path) {
        std::ifstream f(path);
        j = nlohmann::json::parse(f);
        for (const auto& b : j["buffers"]) {
            std::ifstream bf(path.parent_path() / b["uri"].get<std::string>(), std::ios::binary);
            buffers.emplace_back(std::istreambuf_iterator<char>(bf), std::istreambuf_iterator<char>());
        }
    }

    // Accessor `a` as doubles (float or unsigned integer components, not normalized).
    std::vector<double> read(int a, int& comps) const {
        const auto& acc = j["accessors"][a];
        const std::string type = acc["type"];
        comps = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : 4;
        const int ct = acc["componentType"];
        const std::size_t csize = ct == 5126 || ct == 5125 ? 4 : ct == 5123 ? 2 : 1;
        const auto& bv = j["bufferViews"][acc["bufferView"].get<int>()];
        const std::size_t stride = bv.value("byteStride", csize * comps);
        const std::size_t base = bv.value("byteOffset", 0) + acc.value("byteOffset", 0);
        const auto& buf = buffers[bv["buffer"].get<int>()];
        const std::size_t count = acc["count"];
        std::vector<double> out(count * comps);
        for (std::size_t i = 0; i < count; ++i) {
            for (int c = 0; c < comps; ++c) {
                const std::uint8_t* p = buf.data() + base + i * stride + c * csize;
                double v = 0;
                if (ct == 5126) {
                    float f;
                    std::memcpy(&f, p, 4);
                    v = f;
                } else if (ct == 5125) {
                    std::uint32_t u;
                    std::memcpy(&u, p, 4);
                    v = u;
                } else if (ct == 5123) {
                    std::uint16_t u;
                    std::memcpy(&u, p, 2);
                    v = u;
                } else if (ct == 5121) {
                    v = *p;
                } else {
                    throw std::runtime_error("independent reader: unsupported component type");
                }
                out[i * comps + c] = v;
            }
        }
        return out;
    }

    M4 local(const nlohmann::json& n) const {
        if (n.contains("matrix")) {
            M4 m{};
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) m[r][c] = n["matrix"][c * 4 + r].get<double>();
            return m;
        }
        M4 t = identity(), r = identity(), s = identity();
        if (n.contains("translation"))
            for (int i = 0; i < 3; ++i) t[i][3] = n["translation"][i];
        if (n.contains("scale"))
            for (int i = 0; i < 3; ++i) s[i][i] = n["scale"][i];
        if (n.contains("rotation")) {
            double x = n["rotation"][0], y = n["rotation"][1], z = n["rotation"][2], w = n["rotation"][3];
            const double len = std::sqrt(x * x + y * y + z * z + w * w);
            x /= len, y /= len, z /= len, w /= len;
            r[0] = {1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * z * w, 2 * x * z + 2 * y * w, 0};
            r[1] = {2 * x * y + 2 * z * w, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * x * w, 0};
            r[2] = {2 * x * z - 2 * y * w, 2 * y * z + 2 * x * w, 1 - 2 * x * x - 2 * y * y, 0};
        }
        return mul(t, mul(r, s));
    }
};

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
inline std::vector<Prim> world_primitives(const Gltf& g) {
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
                todo.push_back({it->get<int>(), mul(item.world, g.local(g.j["nodes"][it->get<int>()]))});
        }
        if (!node.contains("mesh")) continue;
        const auto& w = item.world;
        // Inverse-transpose of the linear part by cofactors / determinant.
        const double a = w[0][0], b = w[0][1], c = w[0][2], d = w[1][0], e = w[1][1], f = w[1][2],
                     gg = w[2][0], h = w[2][1], i = w[2][2];
        const double det = a * (e * i - f * h) - b * (d * i - f * gg) + c * (d * h - e * gg);
        const double it[3][3] = {{(e * i - f * h) / det, -(d * i - f * gg) / det, (d * h - e * gg) / det},
                                 {-(b * i - c * h) / det, (a * i - c * gg) / det, -(a * h - b * gg) / det},
                                 {(b * f - c * e) / det, -(a * f - c * d) / det, (a * e - b * d) / det}};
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
                std::array<double, 3> r{};
                for (int row = 0; row < 3; ++row)
                    r[row] = w[row][0] * pos[v * 3] + w[row][1] * pos[v * 3 + 1] +
                             w[row][2] * pos[v * 3 + 2] + w[row][3];
                return r;
            };
            auto unit = [](std::array<double, 3> v) {
                const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                return std::array<double, 3>{v[0] / l, v[1] / l, v[2] / l};
            };
            for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
                std::array<std::size_t, 3> v{static_cast<std::size_t>(idx[t]),
                                             static_cast<std::size_t>(idx[t + 1]),
                                             static_cast<std::size_t>(idx[t + 2])};
                std::array<std::array<double, 3>, 3> p{world_p(v[0]), world_p(v[1]), world_p(v[2])};
                std::array<double, 3> flat{};
                if (nrm.empty()) {  // flat normal of the world triangle, facing as the source did
                    const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
                    const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
                    flat = unit({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                 e1[0] * e2[1] - e1[1] * e2[0]});
                    if (det < 0) flat = {-flat[0], -flat[1], -flat[2]};
                }
                for (int k = 0; k < 3; ++k) {
                    Corner corner;
                    corner.p = p[k];
                    if (nrm.empty()) {
                        corner.n = flat;
                    } else {
                        const double* s = &nrm[v[k] * 3];
                        std::array<double, 3> r{};
                        for (int row = 0; row < 3; ++row)
                            r[row] = it[row][0] * s[0] + it[row][1] * s[1] + it[row][2] * s[2];
                        corner.n = unit(r);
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
