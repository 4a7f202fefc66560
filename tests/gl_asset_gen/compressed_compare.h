// Geometry compared as sets of triangles: two compilations (or a compilation and a reference
// list) are equal when every triangle of one has a triangle of the other whose corners match,
// in the same cyclic order (winding kept), within a tolerance. Vertex order and triangle order
// are free (the optimizer and the codecs reorder them).
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/output/compile.h"

namespace verve::gl_asset_gen::test {

// Every diagnostic of `reporter`, one formatted line each (for INFO when a compilation fails).
inline std::string all_diagnostics(const diag::Reporter& reporter) {
    std::string out;
    for (const auto& d : reporter.diagnostics()) out += diag::format(d) + "\n";
    return out;
}

// The mesh of `doc` compiled with meshoptimizer's passes off (Options::optimize), as these
// comparisons compile it; REQUIREs success, with every diagnostic in the failure's message.
inline vmesh::Mesh compile_unoptimized(const Document& doc, diag::Reporter& reporter) {
    Options o;
    o.optimize = false;
    auto c = compile(doc, o, reporter);
    INFO(all_diagnostics(reporter));
    REQUIRE(c);
    return std::move(c->mesh);
}

struct Corner {
    std::array<double, 3> p{};
    std::array<double, 3> n{};  // zero when compared without normals
};
using Triangle = std::array<Corner, 3>;

// Every triangle of every submesh of `mesh`, in world space, with normals when present.
inline std::vector<Triangle> triangles_of(const vmesh::Mesh& mesh) {
    std::vector<Triangle> out;
    for (const auto& s : mesh.submeshes) {
        const auto& pos = s.attributes[static_cast<std::size_t>(vmesh::Attribute::Position)];
        const auto& nrm = s.attributes[static_cast<std::size_t>(vmesh::Attribute::Normal)];
        for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3) {
            Triangle tri;
            for (std::size_t k = 0; k < 3; ++k) {
                const std::size_t v = s.indices[t + k];
                for (std::size_t c = 0; c < 3; ++c) {
                    tri[k].p[c] = pos[v * 3 + c];
                    if (!nrm.empty()) tri[k].n[c] = nrm[v * 3 + c];
                }
            }
            out.push_back(tri);
        }
    }
    return out;
}

inline double diagonal(const std::vector<Triangle>& tris) {
    std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (const auto& t : tris)
        for (const auto& c : t)
            for (std::size_t i = 0; i < 3; ++i) {
                lo[i] = std::min(lo[i], c.p[i]);
                hi[i] = std::max(hi[i], c.p[i]);
            }
    double d = 0;
    for (std::size_t i = 0; i < 3; ++i) d += (hi[i] - lo[i]) * (hi[i] - lo[i]);
    return std::sqrt(d);
}

struct Match {
    std::size_t unmatched = 0;      // triangles of `a` with no partner in `b`
    double max_position_error = 0;  // over the matched corners
    double max_normal_error = 0;
};

// Matches each triangle of `a` to an unused triangle of `b` (same count required by the caller)
// whose corners, in some rotation of b's corners, lie within `pos_tol` (positions) and
// `nrm_tol` (normals). Candidates are found through a grid on the first corner's rounded
// centroid, so large meshes stay fast.
inline Match match_triangles(const std::vector<Triangle>& a, const std::vector<Triangle>& b, double pos_tol,
                             double nrm_tol) {
    const double cell = std::max(pos_tol * 4, 1e-12);
    auto key = [cell](const Triangle& t, std::size_t c) {
        const double x = (t[0].p[c] + t[1].p[c] + t[2].p[c]) / 3;
        return static_cast<long long>(std::floor(x / cell));
    };
    std::map<std::tuple<long long, long long, long long>, std::vector<std::size_t>> grid;
    for (std::size_t i = 0; i < b.size(); ++i) grid[{key(b[i], 0), key(b[i], 1), key(b[i], 2)}].push_back(i);
    std::vector<bool> used(b.size(), false);
    Match m;
    for (const auto& t : a) {
        const auto k = std::make_tuple(key(t, 0), key(t, 1), key(t, 2));
        bool found = false;
        for (long long dx = -1; dx <= 1 && !found; ++dx)
            for (long long dy = -1; dy <= 1 && !found; ++dy)
                for (long long dz = -1; dz <= 1 && !found; ++dz) {
                    const auto it = grid.find({std::get<0>(k) + dx, std::get<1>(k) + dy, std::get<2>(k) + dz});
                    if (it == grid.end()) continue;
                    for (std::size_t j : it->second) {
                        if (used[j]) continue;
                        for (std::size_t rot = 0; rot < 3 && !found; ++rot) {
                            double pe = 0, ne = 0;
                            for (std::size_t c = 0; c < 3; ++c) {
                                const Corner& x = t[c];
                                const Corner& y = b[j][(c + rot) % 3];
                                for (std::size_t i = 0; i < 3; ++i) {
                                    pe = std::max(pe, std::abs(x.p[i] - y.p[i]));
                                    ne = std::max(ne, std::abs(x.n[i] - y.n[i]));
                                }
                            }
                            if (pe <= pos_tol && ne <= nrm_tol) {
                                used[j] = true;
                                found = true;
                                m.max_position_error = std::max(m.max_position_error, pe);
                                m.max_normal_error = std::max(m.max_normal_error, ne);
                            }
                        }
                        if (found) break;
                    }
                }
        if (!found) ++m.unmatched;
    }
    return m;
}

}  // namespace verve::gl_asset_gen::test
