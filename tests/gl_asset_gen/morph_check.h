// Re-applies the deltas a .vmesh stores (decoded from its atlas as a runtime would) for several
// weight vectors and compares the result with morph_reference.h's independent computation from
// the glTF: positions, unit normals and (where given) unit tangents.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "morph_reference.h"
#include "verve/formats/half.h"
#include "verve/formats/vmesh.h"

namespace morph_check {

namespace vm = verve::vmesh;
using reference::V3;

// Delta k (0 position, 1 normal, 2 tangent) of vertex v in target t of submesh s.
inline V3 delta(const vm::Mesh& mesh, const vm::Submesh& s, std::size_t t, std::size_t v, std::size_t k) {
    const std::size_t i = s.morph_base_texel + (t * s.vertex_count + v) * s.morph_texels_per_vertex + k;
    V3 r{};
    for (std::size_t c = 0; c < 3; ++c) {
        if (mesh.morph.encoding == vm::MorphEncoding::Rgba16f) {
            const std::uint8_t* p = &mesh.morph.texels[i * 8 + c * 2];
            r[c] = verve::fmt::half_to_float(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
        } else {
            float f;
            std::memcpy(&f, &mesh.morph.texels[i * 16 + c * 4], 4);
            r[c] = f;
        }
    }
    return r;
}

// Brute force for a coded atlas (int16-meshopt): every stored delta of `coded` against the same
// delta of `exact`, the same input compiled with --geometry raw --morph-precision f32 (the same
// vertex order: quantization comes after optimisation). Positions: the largest Euclidean error
// (atlas units), also per target record; normals and tangents: the largest angle (degrees)
// between n + d and n + stored d, n the exact base vector.
struct DeltaErrors {
    double position = 0, normal_degrees = 0, tangent_degrees = 0;
    std::vector<double> record_position;  // per target record
};
inline double angle_degrees(const V3& a, const V3& b) {
    const V3 c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double s = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    if (s == 0 && d == 0) return 0;
    return std::atan2(s, d) * 180 / 3.14159265358979323846;
}
inline DeltaErrors coded_errors(const vm::Mesh& exact, const vm::Mesh& coded) {
    REQUIRE(exact.morph.encoding == vm::MorphEncoding::Rgba32f);
    REQUIRE(coded.morph.encoding == vm::MorphEncoding::Int16Meshopt);
    REQUIRE(exact.submeshes.size() == coded.submeshes.size());
    REQUIRE(exact.morph.targets.size() == coded.morph.targets.size());
    DeltaErrors e;
    e.record_position.assign(exact.morph.targets.size(), 0.0);
    for (std::size_t i = 0; i < exact.submeshes.size(); ++i) {
        const vm::Submesh& a = exact.submeshes[i];
        const vm::Submesh& b = coded.submeshes[i];
        REQUIRE(a.vertex_count == b.vertex_count);
        REQUIRE(a.morph_target_count == b.morph_target_count);
        REQUIRE(a.morph_texels_per_vertex == b.morph_texels_per_vertex);
        const auto& N = a.attributes[static_cast<std::size_t>(vm::Attribute::Normal)];
        const auto& T = a.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)];
        for (std::size_t t = 0; t < a.morph_target_count; ++t)
            for (std::size_t v = 0; v < a.vertex_count; ++v)
                for (std::size_t k = 0; k < a.morph_texels_per_vertex; ++k) {
                    const V3 d0 = delta(exact, a, t, v, k), d1 = delta(coded, b, t, v, k);
                    if (k == 0) {
                        const double err = reference::dist(d0, d1);
                        e.position = std::max(e.position, err);
                        double& r = e.record_position[a.morph_first_target + t];
                        r = std::max(r, err);
                        continue;
                    }
                    const V3 n =
                        k == 1 ? V3{N[v * 3], N[v * 3 + 1], N[v * 3 + 2]} : V3{T[v * 4], T[v * 4 + 1], T[v * 4 + 2]};
                    const double deg = angle_degrees(reference::add(n, d0, 1), reference::add(n, d1, 1));
                    (k == 1 ? e.normal_degrees : e.tangent_degrees) =
                        std::max(k == 1 ? e.normal_degrees : e.tangent_degrees, deg);
                }
    }
    return e;
}

struct Compiled {  // one compiled vertex morphed by the stored deltas
    V3 p, n, t;
};
inline Compiled morphed(const vm::Mesh& mesh, const vm::Submesh& s, std::size_t v, const std::vector<double>& w) {
    const auto& P = s.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
    const auto& N = s.attributes[static_cast<std::size_t>(vm::Attribute::Normal)];
    const auto& T = s.attributes[static_cast<std::size_t>(vm::Attribute::Tangent)];
    Compiled c{{P[v * 3], P[v * 3 + 1], P[v * 3 + 2]}, {N[v * 3], N[v * 3 + 1], N[v * 3 + 2]}, {}};
    if (!T.empty()) c.t = {T[v * 4], T[v * 4 + 1], T[v * 4 + 2]};
    for (std::size_t t = 0; t < s.morph_target_count; ++t) {
        c.p = reference::add(c.p, delta(mesh, s, t, v, 0), w[t]);
        c.n = reference::add(c.n, delta(mesh, s, t, v, 1), w[t]);
        if (s.morph_texels_per_vertex == 3) c.t = reference::add(c.t, delta(mesh, s, t, v, 2), w[t]);
    }
    c.n = reference::unit(c.n);
    if (!T.empty()) c.t = reference::unit(c.t);
    return c;
}

struct Errors {
    double position = 0, normal = 0, tangent = 0;
    std::size_t vertices = 0, unmatched = 0;
};

// True when w has at most one non-zero weight, and that weight is 1: flat normals of a morphed
// shape are exact only there (they are not linear in the weights).
inline bool one_hot(const std::vector<double>& w) {
    std::size_t nonzero = 0;
    for (double x : w) {
        if (x != 0 && x != 1) return false;
        if (x != 0) ++nonzero;
    }
    return nonzero <= 1;
}

// Compares submesh `s` (baked: world space) with glTF primitive `prim` placed by `world`.
// Each compiled vertex is matched to the reference corners at its base position (and UV) and
// takes the best-fitting one; `diag` scales the position matching tolerance.
inline Errors compare(const vm::Mesh& mesh, const vm::Submesh& s, const reference::MorphPrimitive& prim,
                      const reference::M4& world, const std::vector<std::vector<double>>& weights, double diag) {
    Errors e;
    const bool flat = prim.normal.empty();
    const bool det_negative = reference::det3(world) < 0;
    struct Corner {
        std::size_t corner;
        V3 p;
    };
    std::vector<Corner> corners;
    const std::vector<double> zero(prim.dp.size(), 0.0);
    for (std::size_t c = 0; c < prim.indices.size(); ++c)
        corners.push_back({c, prim.position_at(prim.indices[c], zero, world)});
    std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) { return a.p[0] < b.p[0]; });
    const double match = 1e-4 * diag;
    const auto& uv = s.attributes[static_cast<std::size_t>(vm::Attribute::Uv0)];
    auto ref_normal = [&](std::size_t c, const std::vector<double>& w) {
        if (!flat) return prim.normal_at(prim.indices[c], w, world);
        const std::size_t t = c / 3 * 3;
        const V3 a = prim.position_at(prim.indices[t], w, world), b = prim.position_at(prim.indices[t + 1], w, world),
                 d = prim.position_at(prim.indices[t + 2], w, world);
        const V3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
        V3 n = reference::unit(
            {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
        if (det_negative) n = {-n[0], -n[1], -n[2]};
        return n;
    };
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        const Compiled base = morphed(mesh, s, v, zero);
        auto lo = std::lower_bound(corners.begin(), corners.end(), base.p[0] - match,
                                   [](const Corner& c, double x) { return c.p[0] < x; });
        double best = std::numeric_limits<double>::infinity();
        Errors best_e;
        for (auto it = lo; it != corners.end() && it->p[0] <= base.p[0] + match; ++it) {
            if (reference::dist(it->p, base.p) > match) continue;
            const std::size_t rv = prim.indices[it->corner];
            if (!uv.empty() && !prim.uv0.empty() &&
                (std::abs(uv[v * 2] - prim.uv0[rv * 2]) > 1e-6 ||
                 std::abs(uv[v * 2 + 1] - prim.uv0[rv * 2 + 1]) > 1e-6))
                continue;
            Errors here;
            for (const auto& w : weights) {
                const Compiled c = morphed(mesh, s, v, w);
                here.position = std::max(here.position, reference::dist(c.p, prim.position_at(rv, w, world)));
                if (!flat || one_hot(w))
                    here.normal = std::max(here.normal, reference::dist(c.n, ref_normal(it->corner, w)));
                if (!prim.tangent.empty())
                    here.tangent = std::max(here.tangent, reference::dist(c.t, prim.tangent_at(rv, w, world)));
            }
            const double score = here.position / diag + here.normal + here.tangent;
            if (score < best) {
                best = score;
                best_e = here;
            }
        }
        ++e.vertices;
        if (!std::isfinite(best)) {
            ++e.unmatched;
            continue;
        }
        e.position = std::max(e.position, best_e.position);
        e.normal = std::max(e.normal, best_e.normal);
        e.tangent = std::max(e.tangent, best_e.tangent);
    }
    return e;
}

// The bounding-box diagonal of a primitive's base positions under `world`.
inline double diagonal(const std::vector<const reference::MorphPrimitive*>& prims, const reference::M4& world) {
    V3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto* p : prims)
        for (std::size_t v = 0; v < p->vertices; ++v) {
            const V3 q = reference::point(world, reference::MorphPrimitive::at(p->position, v));
            for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], q[c]), hi[c] = std::max(hi[c], q[c]);
        }
    return reference::dist(lo, hi);
}

}  // namespace morph_check
