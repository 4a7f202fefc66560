// Morph targets (rules in morph.h).
#include "verve/gl_asset_gen/scene/morph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "verve/formats/half.h"
#include "verve/formats/vmesh_morph.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/math/vec3.h"

namespace verve::gl_asset_gen {
namespace {

using Vec3 = std::array<double, 3>;  // common/'s vec3.h gives its dot and length
using math::dot;
using math::length;

Vec3 load3(const float* p) {
    return {p[0], p[1], p[2]};
}
void store3(float* p, const Vec3& v) {
    for (int i = 0; i < 3; ++i) p[i] = static_cast<float>(v[i]);
}
// 3x3 column-major matrix times vector.
Vec3 apply(const double* m, std::size_t stride, const Vec3& v) {
    Vec3 r{};
    for (std::size_t row = 0; row < 3; ++row)
        r[row] = m[row] * v[0] + m[stride + row] * v[1] + m[2 * stride + row] * v[2];
    return r;
}

// The flat normal of triangle (a, b, c), in double like generate_flat_normals; +Z when zero-area.
Vec3 flat_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = length(n);
    if (!(len > 0) || !std::isfinite(len)) return {0, 0, 1};
    return {n[0] / len, n[1] / len, n[2] / len};
}

// The flat normal generate_flat_normals stores, as float (the base the delta is taken from).
Vec3 stored_flat_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = flat_normal(a, b, c);
    return {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])};
}

std::optional<diag::Diagnostic> read_delta(const Document& doc, const std::map<std::string, int>& target,
                                           const std::string& ptr, const char* name, std::uint32_t count,
                                           std::vector<float>& out, diag::Reporter& reporter) {
    const auto it = target.find(name);
    if (it == target.end()) return std::nullopt;
    const std::string here = ptr + "/" + name;
    auto data = read_accessor(doc, it->second, here);
    if (!data) return data.error();
    if (data->components != 3 || doc.model.accessors[static_cast<std::size_t>(it->second)].type != TINYGLTF_TYPE_VEC3) {
        return diag::error("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", doc.file, here,
                           "accessor " + std::to_string(it->second) + " has " + std::to_string(data->components) +
                               " components, but a morph target's " + name + " is VEC3");
    }
    if (data->count != count) {
        return diag::error(
            "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", doc.file, here,
            "has " + std::to_string(data->count) + " elements, but POSITION has " + std::to_string(count));
    }
    const std::uint64_t bad = zero_non_finite(*data);
    if (bad > 0) {
        reporter.warning("ACCESSOR_INVALID_FLOAT", doc.file, "/accessors/" + std::to_string(it->second),
                         std::to_string(bad) + " non-finite values in a morph target's " + name + " replaced by 0");
    }
    // An all-zero delta (a common placeholder) is stored as the absent stream it is equivalent to.
    if (std::all_of(data->values.begin(), data->values.end(), [](float v) { return v == 0.0f; })) return std::nullopt;
    out = std::move(data->values);
    return std::nullopt;
}

}  // namespace

std::optional<diag::Diagnostic> read_morph_targets(const Document& doc, const tinygltf::Primitive& prim,
                                                   const std::string& prim_ptr, Geometry& g, diag::Reporter& reporter) {
    g.targets.clear();
    g.targets.resize(prim.targets.size());
    bool warned = false;
    for (std::size_t t = 0; t < prim.targets.size(); ++t) {
        const std::string ptr = prim_ptr + "/targets/" + std::to_string(t);
        const auto& target = prim.targets[t];
        for (const auto& [name, accessor] : target) {
            (void)accessor;
            if (name != "POSITION" && name != "NORMAL" && name != "TANGENT" && !warned) {
                reporter.warning("MorphAttributeIgnored", doc.file, ptr + "/" + diag::pointer_token(name),
                                 "vmesh morphs positions, normals and tangents only; " + name + " deltas are ignored");
                warned = true;
            }
        }
        Geometry::MorphTarget& out = g.targets[t];
        if (auto e = read_delta(doc, target, ptr, "POSITION", g.vertex_count, out.position, reporter)) return e;
        if (auto e = read_delta(doc, target, ptr, "NORMAL", g.vertex_count, out.normal, reporter)) return e;
        if (auto e = read_delta(doc, target, ptr, "TANGENT", g.vertex_count, out.tangent, reporter)) return e;
    }
    return std::nullopt;
}

void flat_normal_deltas(Geometry& g) {
    for (auto& t : g.targets) {
        t.normal.clear();
        if (t.position.empty()) continue;  // the shape does not move: neither do its flat normals
        t.normal.assign(std::size_t{g.vertex_count} * 3, 0.0f);
        for (std::size_t c = 0; c + 2 < g.indices.size(); c += 3) {
            Vec3 p[3], q[3];
            for (std::size_t k = 0; k < 3; ++k) {
                const std::size_t v = g.indices[c + k];
                p[k] = load3(&g.position[v * 3]);
                q[k] = {p[k][0] + t.position[v * 3], p[k][1] + t.position[v * 3 + 1], p[k][2] + t.position[v * 3 + 2]};
            }
            const Vec3 base = stored_flat_normal(p[0], p[1], p[2]);
            const Vec3 moved = flat_normal(q[0], q[1], q[2]);
            for (std::size_t k = 0; k < 3; ++k)
                store3(&t.normal[std::size_t{g.indices[c + k]} * 3],
                       {moved[0] - base[0], moved[1] - base[1], moved[2] - base[2]});
        }
    }
}

void generated_tangent_deltas(Geometry& g) {
    for (auto& t : g.targets) {
        t.tangent.clear();
        if (t.normal.empty()) continue;  // the normal does not move: the tangent stays orthogonal
        t.tangent.assign(std::size_t{g.vertex_count} * 3, 0.0f);
        for (std::size_t v = 0; v < g.vertex_count; ++v) {
            const Vec3 n0 = load3(&g.normal[v * 3]);
            const Vec3 n1{n0[0] + t.normal[v * 3], n0[1] + t.normal[v * 3 + 1], n0[2] + t.normal[v * 3 + 2]};
            const double nl = length(n1);
            if (!(nl > 0)) continue;
            const Vec3 n{n1[0] / nl, n1[1] / nl, n1[2] / nl};
            const Vec3 t0 = load3(&g.tangent[v * 4]);
            const double d = dot(n, t0);
            const Vec3 r{t0[0] - n[0] * d, t0[1] - n[1] * d, t0[2] - n[2] * d};
            const double rl = length(r);
            if (!(rl > 0)) continue;  // the tangent would lie along the morphed normal: keep it
            store3(&t.tangent[v * 3], {r[0] / rl - t0[0], r[1] / rl - t0[1], r[2] / rl - t0[2]});
        }
    }
}

void prune_morph_streams(Geometry& g) {
    if (!g.tangent.empty()) return;
    for (auto& t : g.targets) t.tangent.clear();
}

void bake_morph_targets(Geometry& g, const BakeTransform& xf) {
    const double* m = xf.world.data();   // column-major 4x4: column c starts at m + 4c
    const double* k = xf.normal.data();  // column-major 3x3
    for (auto& t : g.targets) {
        for (std::size_t v = 0; v < g.vertex_count; ++v) {
            if (!t.position.empty()) store3(&t.position[v * 3], apply(m, 4, load3(&t.position[v * 3])));
            if (!t.normal.empty() && !g.normal.empty()) {
                const double scale = length(apply(k, 3, load3(&g.normal[v * 3])));
                const Vec3 d = apply(k, 3, load3(&t.normal[v * 3]));
                const double s = scale > 0 && std::isfinite(scale) ? 1.0 / scale : 0.0;
                store3(&t.normal[v * 3], {d[0] * s, d[1] * s, d[2] * s});
            }
            if (!t.tangent.empty() && !g.tangent.empty()) {
                const double scale = length(apply(m, 4, load3(&g.tangent[v * 4])));
                const Vec3 d = apply(m, 4, load3(&t.tangent[v * 3]));
                const double s = scale > 0 && std::isfinite(scale) ? 1.0 / scale : 0.0;
                store3(&t.tangent[v * 3], {d[0] * s, d[1] * s, d[2] * s});
            }
        }
    }
}

void morphed_bounds(const Geometry& g, vmesh::MorphEncoding encoding, std::array<float, 3>& lo,
                    std::array<float, 3>& hi) {
    const bool half = encoding == vmesh::MorphEncoding::Rgba16f;
    for (std::size_t v = 0; v < g.vertex_count; ++v) {
        for (std::size_t c = 0; c < 3; ++c) {
            const double p = g.position[v * 3 + c];
            double down = p, up = p;
            for (const auto& t : g.targets) {
                if (t.position.empty()) continue;
                const float f = t.position[v * 3 + c];
                const double d = half ? fmt::half_to_float(fmt::float_to_half(f)) : f;
                (d < 0 ? down : up) += d;
            }
            lo[c] = std::min(lo[c], static_cast<float>(down));
            hi[c] = std::max(hi[c], static_cast<float>(up));
        }
    }
}

Expected<std::vector<vmesh::MorphTarget>> morph_target_table(const Document& doc, int node_index,
                                                             diag::Reporter& reporter) {
    const auto& node = doc.model.nodes[static_cast<std::size_t>(node_index)];
    const auto& mesh = doc.model.meshes[static_cast<std::size_t>(node.mesh)];
    const std::string mptr = "/meshes/" + std::to_string(node.mesh);
    const std::size_t count = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    for (std::size_t p = 1; p < mesh.primitives.size(); ++p) {
        if (mesh.primitives[p].targets.size() != count) {
            return diag::error("MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT", doc.file,
                               mptr + "/primitives/" + std::to_string(p) + "/targets",
                               "has " + std::to_string(mesh.primitives[p].targets.size()) +
                                   " morph targets, but primitive 0 has " + std::to_string(count));
        }
    }
    std::vector<vmesh::MorphTarget> table(count);
    if (count == 0) return table;
    auto weights_from = [&](const std::vector<double>& w, const std::string& ptr,
                            const char* code) -> std::optional<diag::Diagnostic> {
        if (w.empty()) return std::nullopt;
        if (w.size() != count) {
            return diag::error(code, doc.file, ptr,
                               "has " + std::to_string(w.size()) + " entries, but the mesh has " +
                                   std::to_string(count) + " morph targets");
        }
        for (std::size_t t = 0; t < count; ++t) {
            if (!std::isfinite(w[t]))
                return diag::error(code, doc.file, ptr + "/" + std::to_string(t), "is not a finite number");
            table[t].default_weight = static_cast<float>(w[t]);
        }
        return std::nullopt;
    };
    if (auto e = weights_from(mesh.weights, mptr + "/weights", "MESH_INVALID_WEIGHTS_COUNT")) return *e;
    if (auto e =
            weights_from(node.weights, "/nodes/" + std::to_string(node_index) + "/weights", "NODE_WEIGHTS_INVALID"))
        return *e;
    if (mesh.extras.Has("targetNames")) {
        const auto& names = mesh.extras.Get("targetNames");
        bool ok = names.IsArray() && names.ArrayLen() == count;
        for (std::size_t t = 0; ok && t < count; ++t) ok = names.Get(static_cast<int>(t)).IsString();
        if (ok) {
            for (std::size_t t = 0; t < count; ++t) table[t].name = names.Get(static_cast<int>(t)).Get<std::string>();
        } else {
            reporter.warning("MorphNamesIgnored", doc.file, mptr + "/extras/targetNames",
                             "is not an array of " + std::to_string(count) + " strings; the targets stay unnamed");
        }
    }
    return table;
}

std::uint32_t MorphAtlasBuilder::add_targets(std::vector<vmesh::MorphTarget> table) {
    const auto first = static_cast<std::uint32_t>(table_.size());
    for (auto& t : table) table_.push_back(std::move(t));
    return first;
}

void MorphAtlasBuilder::add_submesh(vmesh::Submesh& s, std::size_t submesh_index, std::uint32_t first_target,
                                    std::vector<Geometry::MorphTarget> targets) {
    s.morph_first_target = first_target;
    s.morph_target_count = static_cast<std::uint32_t>(targets.size());
    const bool tangents = !s.attributes[static_cast<std::size_t>(vmesh::Attribute::Tangent)].empty();
    s.morph_texels_per_vertex = tangents ? 3 : 2;
    s.morph_base_texel = 0;
    pending_.push_back({submesh_index, std::move(targets)});
}

std::optional<diag::Diagnostic> MorphAtlasBuilder::finish(vmesh::Mesh& mesh, const std::string& file,
                                                          diag::Reporter& reporter, MorphStats& stats,
                                                          double scene_diagonal) {
    stats = MorphStats{};
    if (pending_.empty()) return std::nullopt;
    std::uint64_t texels = 0;
    for (const Pending& p : pending_) {
        vmesh::Submesh& s = mesh.submeshes[p.submesh];
        s.morph_base_texel = static_cast<std::uint32_t>(texels);
        texels += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
        if (texels > 0xffffffffu) break;  // reported below
    }
    const std::uint64_t width = std::min<std::uint64_t>(options_.max_width, std::max<std::uint64_t>(texels, 1));
    const std::uint64_t height = (texels + width - 1) / width;
    if (height > vmesh::kMaxTextureSize || texels > 0xffffffffu) {
        return diag::error("MorphAtlasTooLarge", file, "/meshes",
                           "the morph deltas need " + std::to_string(texels) + " texels, " + std::to_string(height) +
                               " rows of " + std::to_string(width) + " (vmesh allows " +
                               std::to_string(vmesh::kMaxTextureSize) + " rows)");
    }
    if (height > 2048) {
        reporter.warning(
            "MorphAtlasBeyondWebGL2", file, "/meshes",
            "the morph atlas has " + std::to_string(height) + " rows; WebGL2 guarantees only 2048 (MAX_TEXTURE_SIZE)");
    }
    vmesh::MorphAtlas& atlas = mesh.morph;
    atlas.width = static_cast<std::uint32_t>(width);
    atlas.height = static_cast<std::uint32_t>(height);
    atlas.encoding = encoding();  // a coded atlas starts as the exact floats it is quantized from
    const bool half = atlas.encoding == vmesh::MorphEncoding::Rgba16f;
    const std::size_t texel_bytes = half ? 8 : 16;
    atlas.texels.assign(static_cast<std::size_t>(width * height) * texel_bytes, 0);
    std::vector<double> position_error(table_.size(), 0.0), normal_error(table_.size(), 0.0);

    // Stores one delta at texel i; returns its quantisation error (Euclidean, against the float delta).
    auto put = [&](std::size_t i, const float* d) -> std::optional<double> {
        std::uint8_t* out = atlas.texels.data() + i * texel_bytes;
        if (!half) {
            std::memcpy(out, d, 12);
            return 0.0;
        }
        double err2 = 0;
        for (int c = 0; c < 3; ++c) {
            const std::uint16_t h = fmt::float_to_half(d[c]);
            if (!fmt::half_is_finite(h)) return std::nullopt;
            const double e = double{fmt::half_to_float(h)} - d[c];
            err2 += e * e;
            out[c * 2] = static_cast<std::uint8_t>(h & 0xff);
            out[c * 2 + 1] = static_cast<std::uint8_t>(h >> 8);
        }
        return std::sqrt(err2);
    };
    for (const Pending& p : pending_) {
        const vmesh::Submesh& s = mesh.submeshes[p.submesh];
        const std::size_t tpv = s.morph_texels_per_vertex;
        for (std::size_t t = 0; t < p.targets.size(); ++t) {
            const Geometry::MorphTarget& target = p.targets[t];
            const std::size_t record = s.morph_first_target + t;
            const std::vector<float>* streams[3] = {&target.position, &target.normal, &target.tangent};
            for (std::size_t k = 0; k < tpv; ++k) {
                if (streams[k]->empty()) continue;  // zero texels are already there
                double& worst = k == 0 ? position_error[record] : normal_error[record];
                for (std::size_t v = 0; v < s.vertex_count; ++v) {
                    const std::size_t i = s.morph_base_texel + (t * s.vertex_count + v) * tpv + k;
                    const auto err = put(i, &(*streams[k])[v * 3]);
                    if (!err) {
                        return diag::error("MorphDeltaOutOfRange", file, "/meshes",
                                           "a morph delta of target " + std::to_string(record) + " exceeds " +
                                               "float16's range (65504) after baking; use --morph-precision f32");
                    }
                    if (k == 2) continue;  // tangent errors are not reported separately
                    worst = std::max(worst, *err);
                }
            }
        }
    }
    for (std::size_t t = 0; t < table_.size(); ++t) table_[t].max_error = static_cast<float>(position_error[t]);
    atlas.targets = std::move(table_);
    table_.clear();
    stats.scene_diagonal = scene_diagonal;
    if (options_.coded) code_atlas(mesh, file, reporter, stats, position_error, normal_error);
    for (std::size_t t = 0; t < atlas.targets.size(); ++t) {
        stats.max_position_error = std::max(stats.max_position_error, position_error[t]);
        stats.max_normal_error = std::max(stats.max_normal_error, normal_error[t]);
    }
    stats.encoding = std::string(vmesh::morph_encoding_name(atlas.encoding));
    stats.width = atlas.width;
    stats.height = atlas.height;
    stats.table = atlas.targets;
    stats.morphed_submeshes = static_cast<std::uint32_t>(pending_.size());
    stats.target_normal_error = std::move(normal_error);
    pending_.clear();
    return std::nullopt;
}

void MorphAtlasBuilder::code_atlas(vmesh::Mesh& mesh, const std::string& file, diag::Reporter& reporter,
                                   MorphStats& stats, std::vector<double>& position_error,
                                   std::vector<double>& normal_error) {
    vmesh::MorphAtlas& atlas = mesh.morph;
    const std::vector<std::uint8_t> exact = atlas.texels;
    vmesh::MorphBudget budget{options_.position_budget * stats.scene_diagonal, 1.0, 2.0, {}};
    // Instanced submeshes keep mesh-space deltas: their budget shrinks by the largest instance
    // matrix norm (Frobenius, >= the largest stretch), so the world-space error stays in budget.
    budget.record_scale.assign(atlas.targets.size(), 0.0);
    for (const Pending& p : pending_) {
        const vmesh::Submesh& s = mesh.submeshes[p.submesh];
        const vmesh::Node& node = mesh.nodes[s.node];
        double stretch = node.instance_count == 0 ? 1.0 : 0.0;
        for (std::uint32_t i = node.first_instance; i < node.first_instance + node.instance_count; ++i) {
            const auto& m = mesh.instances[i].world;
            double f = 0;
            for (std::size_t c = 0; c < 3; ++c)
                for (std::size_t r = 0; r < 3; ++r) f += double{m[c * 4 + r]} * m[c * 4 + r];
            stretch = std::max(stretch, std::sqrt(f));
        }
        for (std::size_t t = 0; t < s.morph_target_count; ++t) {
            double& scale = budget.record_scale[s.morph_first_target + t];
            scale = std::max(scale, stretch);
        }
    }
    for (double& scale : budget.record_scale)
        if (!(scale > 0)) scale = 1.0;  // unused records, or degenerate instances
    const auto errors = vmesh::quantize_morph_atlas(mesh, budget);
    if (!errors) {
        reporter.warning("MorphAtlasFloat", file, "/meshes",
                         "the morph deltas cannot be coded within their error budget (1e-4 of the scene diagonal, "
                         "1 degree for normals, 2 for tangents) with 16-bit codes; the atlas stays RGBA32F");
        return;
    }
    stats.target_tangent_error.assign(atlas.targets.size(), 0.0);
    stats.target_bits.assign(atlas.targets.size(), {0, 0, 0});
    for (std::size_t t = 0; t < atlas.targets.size(); ++t) {
        position_error[t] = (*errors)[t].position;
        stats.target_tangent_error[t] = (*errors)[t].tangent_degrees;
        stats.target_bits[t] = (*errors)[t].bits;
        stats.max_tangent_error = std::max(stats.max_tangent_error, (*errors)[t].tangent_degrees);
        stats.max_normal_error_degrees = std::max(stats.max_normal_error_degrees, (*errors)[t].normal_degrees);
    }
    // The normal deltas' Euclidean error (the unit the float atlases report), decoded against exact.
    for (const Pending& p : pending_) {
        const vmesh::Submesh& s = mesh.submeshes[p.submesh];
        for (std::size_t t = 0; t < s.morph_target_count; ++t)
            for (std::size_t v = 0; v < s.vertex_count; ++v) {
                const std::size_t i = s.morph_base_texel + (t * s.vertex_count + v) * s.morph_texels_per_vertex + 1;
                float a[3], b[3];
                std::memcpy(a, exact.data() + i * 16, 12);
                std::memcpy(b, atlas.texels.data() + i * 16, 12);
                const double e = std::sqrt((double{a[0]} - b[0]) * (double{a[0]} - b[0]) +
                                           (double{a[1]} - b[1]) * (double{a[1]} - b[1]) +
                                           (double{a[2]} - b[2]) * (double{a[2]} - b[2]));
                double& worst = normal_error[s.morph_first_target + t];
                worst = std::max(worst, e);
            }
    }
}

}  // namespace verve::gl_asset_gen
