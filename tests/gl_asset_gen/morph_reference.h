// The independent reference of the morph and instancing tests: a primitive's morph targets read by
// reference_gltf.h and morphed with its own math (weights, normal matrix), sharing no code with
// gl_asset_gen, so a mistake in the compiler's weights or transforms cannot hide in both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "reference_gltf.h"

namespace reference {

// One primitive's vertices with their morph targets, in the glTF's local space.
struct MorphPrimitive {
    std::size_t vertices = 0;
    std::vector<double> position, normal, tangent, uv0;  // base attributes (normal/tangent may be empty)
    std::vector<std::vector<double>> dp, dn, dt;         // per target (empty: zero delta)
    std::vector<std::uint32_t> indices;

    MorphPrimitive(const Gltf& g, const nlohmann::json& prim) {
        int c = 0;
        const auto& a = prim["attributes"];
        position = g.read(a["POSITION"], c);
        vertices = position.size() / 3;
        if (a.contains("NORMAL")) normal = g.read(a["NORMAL"], c);
        if (a.contains("TANGENT")) tangent = g.read(a["TANGENT"], c);
        if (a.contains("TEXCOORD_0")) uv0 = g.read(a["TEXCOORD_0"], c);
        if (prim.contains("indices")) {
            for (double i : g.read(prim["indices"], c)) indices.push_back(static_cast<std::uint32_t>(i));
        } else {
            for (std::size_t i = 0; i < vertices; ++i) indices.push_back(static_cast<std::uint32_t>(i));
        }
        for (const auto& t : prim.value("targets", nlohmann::json::array())) {
            dp.push_back(t.contains("POSITION") ? g.read(t["POSITION"], c) : std::vector<double>{});
            dn.push_back(t.contains("NORMAL") ? g.read(t["NORMAL"], c) : std::vector<double>{});
            dt.push_back(t.contains("TANGENT") ? g.read(t["TANGENT"], c) : std::vector<double>{});
        }
    }
    static V3 at(const std::vector<double>& s, std::size_t v, std::size_t n = 3) {
        return {s[v * n], s[v * n + 1], s[v * n + 2]};
    }
    V3 morphed(const std::vector<double>& base, const std::vector<std::vector<double>>& d, std::size_t v,
               const std::vector<double>& w, std::size_t n = 3) const {
        V3 r = at(base, v, n);
        for (std::size_t t = 0; t < d.size(); ++t)
            if (!d[t].empty()) r = add(r, at(d[t], v), w[t]);
        return r;
    }
    // World-space morphed position and unit normal of vertex v under `world` with weights w.
    V3 position_at(std::size_t v, const std::vector<double>& w, const M4& world) const {
        return point(world, morphed(position, dp, v, w));
    }
    V3 normal_at(std::size_t v, const std::vector<double>& w, const M4& world) const {
        return unit(vector(inverse_transpose(world), morphed(normal, dn, v, w)));
    }
    V3 tangent_at(std::size_t v, const std::vector<double>& w, const M4& world) const {
        return unit(vector(world, morphed(tangent, dt, v, w, 4)));
    }
};

}  // namespace reference
