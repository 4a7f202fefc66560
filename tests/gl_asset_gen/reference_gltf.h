// The tests' independent glTF reader, the reference they compare the compiler against: its own
// reading (nlohmann::json, external or data: URI buffers, every component type, normalized
// integers, sparse accessors, accessors without a buffer view), its own row-major double matrices,
// node transforms and EXT_mesh_gpu_instancing math. It shares no code with gl_asset_gen (and must
// not include any of its headers), so a mistake in the compiler's accessors or transforms cannot
// hide in both. morph_reference.h (morphing) and independent_gltf.h (baked world primitives) build
// on it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base64.h"

namespace reference {

using V3 = std::array<double, 3>;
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
inline V3 point(const M4& m, const V3& p) {
    V3 r{};
    for (int i = 0; i < 3; ++i) r[i] = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    return r;
}
inline V3 vector(const M4& m, const V3& v) {
    V3 r{};
    for (int i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    return r;
}
inline double det3(const M4& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}
// The inverse transpose of the 3x3 part (as a 4x4 without translation).
inline M4 inverse_transpose(const M4& m) {
    const double d = det3(m);
    M4 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            r[i][j] = (m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]) / d;  // cofactor (i, j) / det
        }
    r[3][3] = 1;
    return r;
}
inline V3 unit(const V3& v) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return {v[0] / l, v[1] / l, v[2] / l};
}
inline V3 add(const V3& a, const V3& b, double w = 1) {
    return {a[0] + w * b[0], a[1] + w * b[1], a[2] + w * b[2]};
}
inline double dist(const V3& a, const V3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// T * R * S of translation / rotation (x, y, z, w) / scale.
inline M4 trs(const double* t, const double* q, const double* s) {
    M4 T = identity(), R = identity(), S = identity();
    if (t)
        for (int i = 0; i < 3; ++i) T[i][3] = t[i];
    if (s)
        for (int i = 0; i < 3; ++i) S[i][i] = s[i];
    if (q) {
        const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        const double x = q[0] / len, y = q[1] / len, z = q[2] / len, w = q[3] / len;
        R[0] = {1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * z * w, 2 * x * z + 2 * y * w, 0};
        R[1] = {2 * x * y + 2 * z * w, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * x * w, 0};
        R[2] = {2 * x * z - 2 * y * w, 2 * y * z + 2 * x * w, 1 - 2 * x * x - 2 * y * y, 0};
    }
    return mul(T, mul(R, S));
}

struct Gltf {
    nlohmann::json j;
    std::vector<std::vector<std::uint8_t>> buffers;

    explicit Gltf(const std::filesystem::path& path) {
        std::ifstream f(path);
        j = nlohmann::json::parse(f);
        for (const auto& b : j["buffers"]) {
            const std::string uri = b["uri"];
            if (uri.rfind("data:", 0) == 0) {
                buffers.push_back(b64::decode(uri.substr(uri.find(',') + 1)));
                continue;
            }
            std::ifstream bf(path.parent_path() / uri, std::ios::binary);
            buffers.emplace_back(std::istreambuf_iterator<char>(bf), std::istreambuf_iterator<char>());
        }
    }

    static int components(const std::string& type) {
        return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
    }
    // One component at p (glTF 2.0 section 3.11 for normalized integers).
    static double component(const std::uint8_t* p, int ct, bool normalized) {
        switch (ct) {
            case 5126: {
                float f;
                std::memcpy(&f, p, 4);
                return f;
            }
            case 5125: {
                std::uint32_t u;
                std::memcpy(&u, p, 4);
                return u;
            }
            case 5123: {
                std::uint16_t u;
                std::memcpy(&u, p, 2);
                return normalized ? u / 65535.0 : u;
            }
            case 5122: {
                std::int16_t i;
                std::memcpy(&i, p, 2);
                return normalized ? std::max(i / 32767.0, -1.0) : i;
            }
            case 5121: return normalized ? *p / 255.0 : *p;
            case 5120: {
                const auto i = static_cast<std::int8_t>(*p);
                return normalized ? std::max(i / 127.0, -1.0) : i;
            }
            default: throw std::runtime_error("reference reader: unknown component type");
        }
    }
    static std::size_t size_of(int ct) { return ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1; }

    // Elements of a buffer view region as doubles.
    std::vector<double> read_view(int view, std::size_t offset, std::size_t count, int comps, int ct,
                                  bool normalized) const {
        const auto& bv = j["bufferViews"][view];
        const std::size_t csize = size_of(ct);
        const std::size_t stride = bv.value("byteStride", csize * comps);
        const std::size_t base = bv.value("byteOffset", 0) + offset;
        const auto& buf = buffers[bv["buffer"].get<int>()];
        std::vector<double> out(count * comps);
        for (std::size_t i = 0; i < count; ++i)
            for (int c = 0; c < comps; ++c)
                out[i * comps + c] = component(buf.data() + base + i * stride + c * csize, ct, normalized);
        return out;
    }

    // Accessor `a` as doubles, sparse substitution applied.
    std::vector<double> read(int a, int& comps) const {
        const auto& acc = j["accessors"][a];
        comps = components(acc["type"]);
        const int ct = acc["componentType"];
        const bool normalized = acc.value("normalized", false);
        const std::size_t count = acc["count"];
        std::vector<double> out(count * comps, 0.0);
        if (acc.contains("bufferView"))
            out = read_view(acc["bufferView"], acc.value("byteOffset", 0), count, comps, ct, normalized);
        if (acc.contains("sparse")) {
            const auto& sp = acc["sparse"];
            const std::size_t n = sp["count"];
            const auto idx = read_view(sp["indices"]["bufferView"], sp["indices"].value("byteOffset", 0), n, 1,
                                       sp["indices"]["componentType"], false);
            const auto val =
                read_view(sp["values"]["bufferView"], sp["values"].value("byteOffset", 0), n, comps, ct, normalized);
            for (std::size_t k = 0; k < n; ++k)
                for (int c = 0; c < comps; ++c) out[static_cast<std::size_t>(idx[k]) * comps + c] = val[k * comps + c];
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
        std::vector<double> t, q, s;
        if (n.contains("translation")) t = n["translation"].get<std::vector<double>>();
        if (n.contains("rotation")) q = n["rotation"].get<std::vector<double>>();
        if (n.contains("scale")) s = n["scale"].get<std::vector<double>>();
        return trs(t.empty() ? nullptr : t.data(), q.empty() ? nullptr : q.data(), s.empty() ? nullptr : s.data());
    }

    // World matrix of every node of the default scene (identity for nodes outside it).
    std::vector<M4> world_matrices() const {
        std::vector<M4> world(j["nodes"].size(), identity());
        std::vector<std::pair<int, M4>> todo;
        for (const auto& root : j["scenes"][j.value("scene", 0)]["nodes"])
            todo.push_back({root.get<int>(), local(j["nodes"][root.get<int>()])});
        while (!todo.empty()) {
            const auto [node, m] = todo.back();
            todo.pop_back();
            world[static_cast<std::size_t>(node)] = m;
            const auto& n = j["nodes"][node];
            if (n.contains("children"))
                for (const auto& c : n["children"])
                    todo.push_back({c.get<int>(), mul(m, local(j["nodes"][c.get<int>()]))});
        }
        return world;
    }

    // The EXT_mesh_gpu_instancing world matrices of `node` (world * T R S per instance).
    std::vector<M4> instance_matrices(int node, const M4& world) const {
        const auto& attrs = j["nodes"][node]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"];
        std::vector<double> t, r, s;
        int c = 0;
        std::size_t count = 0;
        if (attrs.contains("TRANSLATION")) t = read(attrs["TRANSLATION"], c), count = t.size() / 3;
        if (attrs.contains("ROTATION")) r = read(attrs["ROTATION"], c), count = r.size() / 4;
        if (attrs.contains("SCALE")) s = read(attrs["SCALE"], c), count = s.size() / 3;
        std::vector<M4> out;
        for (std::size_t i = 0; i < count; ++i)
            out.push_back(mul(world, trs(t.empty() ? nullptr : &t[i * 3], r.empty() ? nullptr : &r[i * 4],
                                         s.empty() ? nullptr : &s[i * 3])));
        return out;
    }
};

}  // namespace reference
