// Primitives (rules in primitives.h).
#include "verve/gl_asset_gen/geometry/primitives.h"

#include <cmath>

#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/scene/morph.h"

namespace verve::gl_asset_gen {
namespace {

// Reads attribute `name` of the primitive into `out`, expecting one of the accessor types in
// `allowed` (component counts). Leaves `out` empty when the attribute is absent.
std::optional<diag::Diagnostic> read_attribute(const Document& doc, const tinygltf::Primitive& prim,
                                               const std::string& prim_ptr, const std::string& name,
                                               std::initializer_list<std::uint32_t> allowed, AccessorData& out,
                                               diag::Reporter& reporter) {
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return std::nullopt;
    const std::string ptr = prim_ptr + "/attributes/" + diag::pointer_token(name);
    auto data = read_accessor(doc, it->second, ptr);
    if (!data) return data.error();
    bool ok = false;
    for (auto c : allowed) ok = ok || c == data->components;
    const auto& a = doc.model.accessors[static_cast<std::size_t>(it->second)];
    if (!ok || a.type == TINYGLTF_TYPE_MAT2) {
        return diag::error("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", doc.file, ptr,
                           "accessor " + std::to_string(it->second) + " has " + std::to_string(data->components) +
                               " components, which " + name + " does not allow");
    }
    const std::uint64_t bad = zero_non_finite(*data);
    if (bad > 0) {
        reporter.warning("ACCESSOR_INVALID_FLOAT", doc.file, "/accessors/" + std::to_string(it->second),
                         std::to_string(bad) + " non-finite values in " + name + " replaced by 0");
    }
    out = std::move(*data);
    return std::nullopt;
}

void normalize3(float* v) {
    const double x = v[0], y = v[1], z = v[2];
    const double len = std::sqrt(x * x + y * y + z * z);
    if (len > 0 && std::isfinite(len)) {
        v[0] = static_cast<float>(x / len);
        v[1] = static_cast<float>(y / len);
        v[2] = static_cast<float>(z / len);
    } else {
        v[0] = 0;
        v[1] = 0;
        v[2] = 1;
    }
}

}  // namespace

void generate_flat_normals(Geometry& g) {
    // Unweld: corner i of the list becomes vertex i.
    std::vector<std::uint32_t> remap(g.indices.begin(), g.indices.end());
    gather_vertices(g, remap);
    for (std::size_t i = 0; i < g.indices.size(); ++i) g.indices[i] = static_cast<std::uint32_t>(i);
    g.normal.assign(std::size_t{g.vertex_count} * 3, 0.0f);
    for (std::size_t t = 0; t + 2 < g.indices.size(); t += 3) {
        const float* p0 = &g.position[t * 3];
        const float* p1 = p0 + 3;
        const float* p2 = p0 + 6;
        const double e1[3] = {double{p1[0]} - p0[0], double{p1[1]} - p0[1], double{p1[2]} - p0[2]};
        const double e2[3] = {double{p2[0]} - p0[0], double{p2[1]} - p0[1], double{p2[2]} - p0[2]};
        // The cross product and its normalisation in double (a float cross product of a small
        // triangle may underflow).
        float n[3] = {0, 0, 1};
        const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                     cz = e1[0] * e2[1] - e1[1] * e2[0];
        const double len = std::sqrt(cx * cx + cy * cy + cz * cz);
        if (len > 0 && std::isfinite(len)) {
            n[0] = static_cast<float>(cx / len);
            n[1] = static_cast<float>(cy / len);
            n[2] = static_cast<float>(cz / len);
        }
        for (std::size_t k = 0; k < 3; ++k) {
            for (std::size_t c = 0; c < 3; ++c) g.normal[(t + k) * 3 + c] = n[c];
        }
    }
}

Expected<std::optional<Geometry>> read_primitive(const Document& doc, int mesh_index, int prim_index,
                                                 diag::Reporter& reporter, PrimitiveStats& stats) {
    const auto& prim =
        doc.model.meshes[static_cast<std::size_t>(mesh_index)].primitives[static_cast<std::size_t>(prim_index)];
    const std::string ptr = "/meshes/" + std::to_string(mesh_index) + "/primitives/" + std::to_string(prim_index);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
        mode == TINYGLTF_MODE_LINE_STRIP) {
        reporter.warning("PrimitiveSkipped", doc.file, ptr + "/mode",
                         "points and lines are not compiled (vmesh stores triangles only)");
        return std::optional<Geometry>{};
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        return diag::error("INVALID_PRIMITIVE_MODE", doc.file, ptr + "/mode",
                           "is " + std::to_string(mode) + ", not a glTF 2.0 primitive mode");
    }
    if (prim.attributes.find("POSITION") == prim.attributes.end()) {
        reporter.warning("MESH_PRIMITIVE_NO_POSITION", doc.file, ptr + "/attributes",
                         "the primitive has no POSITION and is skipped");
        return std::optional<Geometry>{};
    }

    AccessorData pos, nrm, tan, uv0, uv1, col;
    struct Want {
        const char* name;
        std::initializer_list<std::uint32_t> comps;
        AccessorData* out;
    };
    const Want wants[] = {{"POSITION", {3}, &pos},   {"NORMAL", {3}, &nrm},     {"TANGENT", {4}, &tan},
                          {"TEXCOORD_0", {2}, &uv0}, {"TEXCOORD_1", {2}, &uv1}, {"COLOR_0", {3, 4}, &col}};
    for (const auto& w : wants) {
        if (auto err = read_attribute(doc, prim, ptr, w.name, w.comps, *w.out, reporter)) return *err;
        if (w.out != &pos && !w.out->values.empty() && w.out->count != pos.count) {
            return diag::error(
                "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", doc.file, ptr + "/attributes/" + std::string(w.name),
                "has " + std::to_string(w.out->count) + " elements, but POSITION has " + std::to_string(pos.count));
        }
    }

    Geometry g;
    g.vertex_count = pos.count;
    g.position = std::move(pos.values);
    g.normal = std::move(nrm.values);
    g.tangent = std::move(tan.values);
    g.uv0 = std::move(uv0.values);
    g.uv1 = std::move(uv1.values);
    if (!col.values.empty()) {
        if (col.components == 4) {
            g.color = std::move(col.values);
        } else {
            g.color.resize(std::size_t{g.vertex_count} * 4);
            for (std::size_t v = 0; v < g.vertex_count; ++v) {
                for (std::size_t c = 0; c < 3; ++c) g.color[v * 4 + c] = col.values[v * 3 + c];
                g.color[v * 4 + 3] = 1.0f;
            }
        }
    }

    std::vector<std::uint32_t> list;
    if (prim.indices >= 0) {
        auto idx = read_indices(doc, prim.indices, ptr + "/indices");
        if (!idx) return idx.error();
        for (std::size_t i = 0; i < idx->size(); ++i) {
            if ((*idx)[i] >= g.vertex_count) {
                return diag::error("ACCESSOR_INDEX_OOB", doc.file, ptr + "/indices",
                                   "index " + std::to_string(i) + " is " + std::to_string((*idx)[i]) +
                                       ", but the primitive has " + std::to_string(g.vertex_count) + " vertices");
            }
        }
        list = std::move(*idx);
    } else {
        list.resize(g.vertex_count);
        for (std::uint32_t i = 0; i < g.vertex_count; ++i) list[i] = i;
    }

    if (mode == TINYGLTF_MODE_TRIANGLES) {
        list.resize(list.size() / 3 * 3);  // a trailing partial triangle is ignored, as by GL
        g.indices = std::move(list);
    } else {
        ++stats.strips_and_fans;
        const std::size_t n = list.size() >= 3 ? list.size() - 2 : 0;
        g.indices.reserve(n * 3);
        for (std::size_t i = 0; i < n; ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {  // {v_i, v_(i+1+i%2), v_(i+2-i%2)}
                g.indices.push_back(list[i]);
                g.indices.push_back(list[i + 1 + i % 2]);
                g.indices.push_back(list[i + 2 - i % 2]);
            } else {  // fan: {v_(i+1), v_(i+2), v_0}
                g.indices.push_back(list[i + 1]);
                g.indices.push_back(list[i + 2]);
                g.indices.push_back(list[0]);
            }
        }
    }

    // Morph deltas are read per source vertex, before flat normals unweld the triangles.
    if (auto err = read_morph_targets(doc, prim, ptr, g, reporter)) return *err;
    if (g.normal.empty()) {
        ++stats.flat_normals_generated;
        generate_flat_normals(g);
        flat_normal_deltas(g);
    } else {
        for (std::size_t v = 0; v < g.vertex_count; ++v) normalize3(&g.normal[v * 3]);
    }
    for (std::size_t v = 0; v < g.tangent.size() / 4; ++v) {
        float* t = &g.tangent[v * 4];
        normalize3(t);
        t[3] = t[3] < 0 ? -1.0f : 1.0f;
    }
    return std::optional<Geometry>{std::move(g)};
}

}  // namespace verve::gl_asset_gen
