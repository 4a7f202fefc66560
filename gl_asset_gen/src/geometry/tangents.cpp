// Tangents: MikkTSpace (see tangents.h). Step names and order follow the reference
// mikktspace.c (genTangSpace): weld, mark degenerates, InitTriInfo, BuildNeighbors,
// Build4RuleGroups, GenerateTSpaces (EvalTspace), DegenEpilogue. Only triangles enter (no quads),
// so the reference's quad special cases never apply. Arithmetic is float, as in the reference.
#include "verve/gl_asset_gen/geometry/tangents.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "verve/math/vec3.h"

namespace verve::gl_asset_gen {
namespace {

// Float 3-vectors as in the reference (common/'s vec3.h; normalize is only called on non-zero
// vectors here, as in mikktspace.c).
using V3 = math::Vec3<float>;
using math::dot;
using math::length;
using math::normalize;
bool not_zero(float f) {
    return std::fabs(f) > FLT_MIN;
}
bool v_not_zero(V3 v) {
    return not_zero(v.x) || not_zero(v.y) || not_zero(v.z);
}
bool veq(V3 a, V3 b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

[[maybe_unused]] constexpr int kMarkDegenerate =
    1;  // MikkTSpace's flag, kept for the set; clang -Wunused-const-variable
constexpr int kOrientPreserving = 8;
constexpr int kGroupWithAny = 4;

struct TriInfo {
    int neighbors[3] = {-1, -1, -1};
    int group[3] = {-1, -1, -1};  // index into groups
    V3 os, ot;
    float mag_s = 0, mag_t = 0;
    int flag = 0;
};

struct Group {
    int vertex = 0;  // the welded vertex this group is about
    bool orient_preserving = false;
    std::size_t first = 0;  // into the shared face buffer
    std::size_t count = 0;
};

struct TSpace {
    V3 os{1, 0, 0};
    V3 ot{0, 1, 0};
    float mag_s = 1, mag_t = 1;
    bool orient = false;
    bool set = false;
};

struct Input {
    const std::vector<float>& pos;
    const std::vector<float>& nrm;
    const std::vector<float>& uv;
    V3 p(int v) const { return {pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]}; }
    V3 n(int v) const { return {nrm[v * 3], nrm[v * 3 + 1], nrm[v * 3 + 2]}; }
    V3 t(int v) const { return {uv[v * 2], uv[v * 2 + 1], 1.0f}; }
};

std::uint32_t float_key(float f) {
    if (f == 0.0f) f = 0.0f;  // -0 welds with +0, as the reference's == comparison does
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// Weld: corners with identical position, normal and texcoord share one index (the first vertex
// holding that data), as the reference's GenerateSharedVerticesIndexList does on unindexed input.
std::vector<int> weld(const Input& in, const std::vector<std::uint32_t>& indices) {
    struct Key {
        std::array<std::uint32_t, 8> k;
        bool operator==(const Key& o) const { return k == o.k; }
    };
    struct Hash {
        std::size_t operator()(const Key& key) const {
            std::uint64_t h = 1469598103934665603ull;
            for (auto v : key.k) h = (h ^ v) * 1099511628211ull;
            return static_cast<std::size_t>(h);
        }
    };
    const std::size_t vertex_count = in.pos.size() / 3;
    std::vector<int> rep_of_vertex(vertex_count, -1);
    std::unordered_map<Key, int, Hash> seen;
    seen.reserve(vertex_count);
    std::vector<int> out(indices.size());
    for (std::size_t c = 0; c < indices.size(); ++c) {
        const std::uint32_t v = indices[c];
        if (rep_of_vertex[v] < 0) {
            Key key{{float_key(in.pos[v * 3]), float_key(in.pos[v * 3 + 1]), float_key(in.pos[v * 3 + 2]),
                     float_key(in.nrm[v * 3]), float_key(in.nrm[v * 3 + 1]), float_key(in.nrm[v * 3 + 2]),
                     float_key(in.uv[v * 2]), float_key(in.uv[v * 2 + 1])}};
            rep_of_vertex[v] = seen.emplace(key, static_cast<int>(v)).first->second;
        }
        out[c] = rep_of_vertex[v];
    }
    return out;
}

// InitTriInfo: first-order derivatives (thesis eq. 18 and 19) and flags per good triangle.
void init_tri_info(const Input& in, const std::vector<int>& tri, std::vector<TriInfo>& info) {
    for (std::size_t f = 0; f < info.size(); ++f) {
        TriInfo& ti = info[f];
        ti.flag |= kGroupWithAny;  // assumed bad
        const V3 v1 = in.p(tri[f * 3]), v2 = in.p(tri[f * 3 + 1]), v3 = in.p(tri[f * 3 + 2]);
        const V3 t1 = in.t(tri[f * 3]), t2 = in.t(tri[f * 3 + 1]), t3 = in.t(tri[f * 3 + 2]);
        const float t21x = t2.x - t1.x, t21y = t2.y - t1.y, t31x = t3.x - t1.x, t31y = t3.y - t1.y;
        const V3 d1 = v2 - v1, d2 = v3 - v1;
        const float signed_area = t21x * t31y - t21y * t31x;
        const V3 os = t31y * d1 - t21y * d2;     // eq. 18
        const V3 ot = (-t31x) * d1 + t21x * d2;  // eq. 19
        if (signed_area > 0) ti.flag |= kOrientPreserving;
        if (not_zero(signed_area)) {
            const float abs_area = std::fabs(signed_area);
            const float len_os = length(os), len_ot = length(ot);
            const float s = (ti.flag & kOrientPreserving) == 0 ? -1.0f : 1.0f;
            if (not_zero(len_os)) ti.os = (s / len_os) * os;
            if (not_zero(len_ot)) ti.ot = (s / len_ot) * ot;
            ti.mag_s = len_os / abs_area;
            ti.mag_t = len_ot / abs_area;
            if (not_zero(ti.mag_s) && not_zero(ti.mag_t)) ti.flag &= ~kGroupWithAny;
        }
    }
}

// The edge of triangle `t` between welded vertices a and b: its number and its direction.
void get_edge(int& i0, int& i1, int& edge, const int* t, int a, int b) {
    if (t[0] == a || t[0] == b) {
        if (t[1] == a || t[1] == b) {
            edge = 0;
            i0 = t[0];
            i1 = t[1];
        } else {
            edge = 2;
            i0 = t[2];
            i1 = t[0];
        }
    } else {
        edge = 1;
        i0 = t[1];
        i1 = t[2];
    }
}

// BuildNeighborsFast: edges sorted by (min index, max index, face); each edge pairs with the first
// later unassigned edge of opposite direction (so butterfly edges resolve as in the reference).
void build_neighbors(const std::vector<int>& tri, std::vector<TriInfo>& info) {
    struct Edge {
        int i0, i1, f;
    };
    const std::size_t n = info.size() * 3;
    std::vector<Edge> edges(n);
    for (std::size_t f = 0; f < info.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            const int a = tri[f * 3 + i], b = tri[f * 3 + (i < 2 ? i + 1 : 0)];
            edges[f * 3 + i] = {std::min(a, b), std::max(a, b), static_cast<int>(f)};
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        if (x.i0 != y.i0) return x.i0 < y.i0;
        if (x.i1 != y.i1) return x.i1 < y.i1;
        return x.f < y.f;
    });
    for (std::size_t i = 0; i < n; ++i) {
        const Edge& e = edges[i];
        int i0a, i1a, ea;
        get_edge(i0a, i1a, ea, &tri[e.f * 3], e.i0, e.i1);
        if (info[e.f].neighbors[ea] != -1) continue;
        for (std::size_t j = i + 1; j < n && edges[j].i0 == e.i0 && edges[j].i1 == e.i1; ++j) {
            const int t = edges[j].f;
            int i0b, i1b, eb;
            get_edge(i1b, i0b, eb, &tri[t * 3], edges[j].i0, edges[j].i1);
            if (i0a == i0b && i1a == i1b && info[t].neighbors[eb] == -1) {
                info[e.f].neighbors[ea] = t;
                info[t].neighbors[eb] = e.f;
                break;
            }
        }
    }
}

int corner_of(const int* t, int vertex) {
    return t[0] == vertex ? 0 : t[1] == vertex ? 1 : 2;
}

// Build4RuleGroups with AssignRecur as an explicit stack (same visiting order: the left
// neighbour's whole walk before the right one), so large meshes cannot overflow the call stack.
std::vector<Group> build_groups(const std::vector<int>& tri, std::vector<TriInfo>& info, std::vector<int>& faces) {
    std::vector<Group> groups;
    faces.clear();
    faces.reserve(info.size() * 3);
    std::vector<int> stack;
    for (std::size_t f = 0; f < info.size(); ++f) {
        for (int i = 0; i < 3; ++i) {
            if ((info[f].flag & kGroupWithAny) != 0 || info[f].group[i] != -1) continue;
            const int gi = static_cast<int>(groups.size());
            Group g;
            g.vertex = tri[f * 3 + i];
            g.orient_preserving = (info[f].flag & kOrientPreserving) != 0;
            g.first = faces.size();
            groups.push_back(g);
            info[f].group[i] = gi;
            faces.push_back(static_cast<int>(f));
            stack.clear();
            const int right = info[f].neighbors[i > 0 ? i - 1 : 2];
            const int left = info[f].neighbors[i];
            if (right >= 0) stack.push_back(right);
            if (left >= 0) stack.push_back(left);
            while (!stack.empty()) {
                const int t = stack.back();
                stack.pop_back();
                TriInfo& my = info[static_cast<std::size_t>(t)];
                const int k = corner_of(&tri[static_cast<std::size_t>(t) * 3], g.vertex);
                if (my.group[k] != -1) continue;
                if ((my.flag & kGroupWithAny) != 0 && my.group[0] == -1 && my.group[1] == -1 && my.group[2] == -1) {
                    // The first group to reach a group-with-anything triangle decides its orientation.
                    my.flag &= ~kOrientPreserving;
                    my.flag |= g.orient_preserving ? kOrientPreserving : 0;
                }
                if (((my.flag & kOrientPreserving) != 0) != g.orient_preserving) continue;
                faces.push_back(t);
                my.group[k] = gi;
                const int r = my.neighbors[k > 0 ? k - 1 : 2];
                const int l = my.neighbors[k];
                if (r >= 0) stack.push_back(r);
                if (l >= 0) stack.push_back(l);
            }
            groups[static_cast<std::size_t>(gi)].count = faces.size() - groups[static_cast<std::size_t>(gi)].first;
        }
    }
    return groups;
}

V3 project(V3 v, V3 n) {
    V3 r = v - dot(n, v) * n;
    return v_not_zero(r) ? normalize(r) : r;
}

// EvalTspace: the angle-weighted average of the projected per-face directions at one vertex.
TSpace eval_tspace(const Input& in, const std::vector<int>& members, const std::vector<int>& tri,
                   const std::vector<TriInfo>& info, int vertex) {
    TSpace res;
    res.os = {};
    res.ot = {};
    res.mag_s = 0;
    res.mag_t = 0;
    float angle_sum = 0;
    for (int f : members) {
        const TriInfo& ti = info[static_cast<std::size_t>(f)];
        if ((ti.flag & kGroupWithAny) != 0) continue;
        const int* t = &tri[static_cast<std::size_t>(f) * 3];
        const int i = corner_of(t, vertex);
        const V3 n = in.n(t[i]);
        const V3 os = project(ti.os, n), ot = project(ti.ot, n);
        const int i2 = t[i < 2 ? i + 1 : 0], i1 = t[i], i0 = t[i > 0 ? i - 1 : 2];
        const V3 p0 = in.p(i0), p1 = in.p(i1), p2 = in.p(i2);
        const V3 v1 = project(p0 - p1, n), v2 = project(p2 - p1, n);
        const float c = std::clamp(dot(v1, v2), -1.0f, 1.0f);
        const float angle = static_cast<float>(std::acos(static_cast<double>(c)));
        res.os = res.os + angle * os;
        res.ot = res.ot + angle * ot;
        res.mag_s += angle * ti.mag_s;
        res.mag_t += angle * ti.mag_t;
        angle_sum += angle;
    }
    if (v_not_zero(res.os)) res.os = normalize(res.os);
    if (v_not_zero(res.ot)) res.ot = normalize(res.ot);
    if (angle_sum > 0) {
        res.mag_s /= angle_sum;
        res.mag_t /= angle_sum;
    }
    return res;
}

// GenerateTSpaces with the reference's default angular threshold (180 degrees: cos = -1).
void generate_tspaces(const Input& in, const std::vector<Group>& groups, const std::vector<int>& faces,
                      const std::vector<int>& tri, const std::vector<TriInfo>& info, std::vector<TSpace>& out) {
    constexpr float kThresCos = -1.0f;
    std::vector<int> members;
    std::vector<std::vector<int>> unique_members;
    std::vector<TSpace> unique_spaces;
    std::vector<V3> os_proj, ot_proj;
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
        const Group& g = groups[gi];
        unique_members.clear();
        unique_spaces.clear();
        const V3 n = in.n(g.vertex);
        os_proj.resize(g.count);
        ot_proj.resize(g.count);
        for (std::size_t j = 0; j < g.count; ++j) {
            const TriInfo& tj = info[static_cast<std::size_t>(faces[g.first + j])];
            os_proj[j] = project(tj.os, n);
            ot_proj[j] = project(tj.ot, n);
        }
        for (std::size_t i = 0; i < g.count; ++i) {
            const int f = faces[g.first + i];
            const TriInfo& tf = info[static_cast<std::size_t>(f)];
            const int corner = tf.group[0] == static_cast<int>(gi) ? 0 : tf.group[1] == static_cast<int>(gi) ? 1 : 2;
            members.clear();
            for (std::size_t j = 0; j < g.count; ++j) {
                const int t = faces[g.first + j];
                const bool any = ((tf.flag | info[static_cast<std::size_t>(t)].flag) & kGroupWithAny) != 0;
                const float cos_s = dot(os_proj[i], os_proj[j]);
                const float cos_t = dot(ot_proj[i], ot_proj[j]);
                if (any || f == t || (cos_s > kThresCos && cos_t > kThresCos)) members.push_back(t);
            }
            std::sort(members.begin(), members.end());
            std::size_t l = 0;
            while (l < unique_members.size() && unique_members[l] != members) ++l;
            if (l == unique_members.size()) {
                unique_members.push_back(members);
                unique_spaces.push_back(eval_tspace(in, members, tri, info, g.vertex));
            }
            TSpace ts = unique_spaces[l];
            ts.orient = g.orient_preserving;
            ts.set = true;
            out[static_cast<std::size_t>(f) * 3 + static_cast<std::size_t>(corner)] = ts;
        }
    }
}

V3 orthogonal_unit(V3 n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
}

}  // namespace

std::vector<float> mikktspace_corner_tangents(const std::vector<float>& position, const std::vector<float>& normal,
                                              const std::vector<float>& uv, const std::vector<std::uint32_t>& indices) {
    const Input in{position, normal, uv};
    const std::size_t tri_count = indices.size() / 3;
    const std::vector<int> welded = weld(in, indices);

    // Degenerate triangles (two equal positions) leave the main pass; good ones keep their order.
    std::vector<int> good_tri;          // welded indices of the good triangles, 3 each
    std::vector<std::size_t> good_src;  // original triangle of each good one
    std::vector<std::size_t> degenerate;
    good_tri.reserve(welded.size());
    for (std::size_t t = 0; t < tri_count; ++t) {
        const V3 p0 = in.p(welded[t * 3]), p1 = in.p(welded[t * 3 + 1]), p2 = in.p(welded[t * 3 + 2]);
        if (veq(p0, p1) || veq(p0, p2) || veq(p1, p2)) {
            degenerate.push_back(t);
        } else {
            good_src.push_back(t);
            good_tri.insert(good_tri.end(), welded.begin() + static_cast<std::ptrdiff_t>(t * 3),
                            welded.begin() + static_cast<std::ptrdiff_t>(t * 3 + 3));
        }
    }

    std::vector<TriInfo> info(good_src.size());
    init_tri_info(in, good_tri, info);
    build_neighbors(good_tri, info);
    std::vector<int> faces;
    const std::vector<Group> groups = build_groups(good_tri, info, faces);
    std::vector<TSpace> good_spaces(good_tri.size());
    generate_tspaces(in, groups, faces, good_tri, info, good_spaces);

    std::vector<TSpace> spaces(indices.size());
    for (std::size_t g = 0; g < good_src.size(); ++g) {
        for (std::size_t k = 0; k < 3; ++k) spaces[good_src[g] * 3 + k] = good_spaces[g * 3 + k];
    }
    // DegenEpilogue: a degenerate corner copies the space of the first good corner on its vertex.
    if (!degenerate.empty()) {
        std::unordered_map<int, std::size_t> first_good;
        for (std::size_t c = 0; c < good_tri.size(); ++c) first_good.emplace(good_tri[c], c);
        for (std::size_t t : degenerate) {
            for (std::size_t k = 0; k < 3; ++k) {
                const auto it = first_good.find(welded[t * 3 + k]);
                if (it != first_good.end()) spaces[t * 3 + k] = good_spaces[it->second];
            }
        }
    }

    std::vector<float> out(indices.size() * 4);
    for (std::size_t c = 0; c < indices.size(); ++c) {
        const TSpace& s = spaces[c];
        V3 t = s.os;
        const V3 n = in.n(static_cast<int>(indices[c]));
        if (!s.set || !v_not_zero(t) || !std::isfinite(t.x + t.y + t.z)) t = orthogonal_unit(n);
        out[c * 4] = t.x;
        out[c * 4 + 1] = t.y;
        out[c * 4 + 2] = t.z;
        out[c * 4 + 3] = s.orient ? -1.0f : 1.0f;  // glTF convention: the reference's sign negated
    }
    return out;
}

void generate_tangents(Geometry& g, const std::vector<float>& uv) {
    const std::vector<float> corner = mikktspace_corner_tangents(g.position, g.normal, uv, g.indices);
    // Re-index: one output vertex per (source vertex, tangent) pair.
    std::vector<std::uint32_t> remap;
    std::vector<float> tangents;
    remap.reserve(g.vertex_count);
    std::vector<std::int64_t> first(g.vertex_count, -1);  // first output vertex of each source vertex
    std::vector<std::int64_t> next;                       // chain of output vertices per source vertex
    for (std::size_t c = 0; c < g.indices.size(); ++c) {
        const std::uint32_t v = g.indices[c];
        const float* t = &corner[c * 4];
        std::int64_t found = -1;
        for (std::int64_t o = first[v]; o >= 0; o = next[static_cast<std::size_t>(o)]) {
            if (std::memcmp(&tangents[static_cast<std::size_t>(o) * 4], t, 16) == 0) {
                found = o;
                break;
            }
        }
        if (found < 0) {
            found = static_cast<std::int64_t>(remap.size());
            remap.push_back(v);
            tangents.insert(tangents.end(), t, t + 4);
            next.push_back(first[v]);
            first[v] = found;
        }
        g.indices[c] = static_cast<std::uint32_t>(found);
    }
    gather_vertices(g, remap);
    g.tangent = std::move(tangents);
}

}  // namespace verve::gl_asset_gen
