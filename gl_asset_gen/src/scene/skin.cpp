// Skins baked in the rest pose, animations reported as ignored (the math is in skin.h).
#include "verve/gl_asset_gen/scene/skin.h"

#include <cmath>
#include <cstring>
#include <map>

#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/scene/bake_transforms.h"

namespace verve::gl_asset_gen {
namespace {

using Vec3 = std::array<double, 3>;

// The global matrix of every node (parents first, iteratively). Contract: a validated forest.
std::vector<Mat4> world_matrices(const tinygltf::Model& m) {
    const std::size_t n = m.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        for (int c : m.nodes[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
    std::vector<Mat4> world(n, kIdentity);
    std::vector<bool> done(n, false);
    std::vector<std::size_t> chain;
    for (std::size_t i = 0; i < n; ++i) {
        chain.clear();
        for (int cur = static_cast<int>(i); cur >= 0 && !done[static_cast<std::size_t>(cur)];
             cur = parent[static_cast<std::size_t>(cur)])
            chain.push_back(static_cast<std::size_t>(cur));
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const int p = parent[*it];
            const Mat4 local = local_matrix(m.nodes[*it]);
            world[*it] = p < 0 ? local : multiply(world[static_cast<std::size_t>(p)], local);
            done[*it] = true;
        }
    }
    return world;
}

// One vertex's blended matrix, and what its normals and tangents need.
struct Blend {
    Mat4 s{};
    std::array<double, 9> cof{};  // sign(det) * cof(A), column-major
    double det = 1;
};

Blend blend_of(const Mat4& s) {
    Blend b;
    b.s = s;
    const Vec3 c0{s[0], s[1], s[2]}, c1{s[4], s[5], s[6]}, c2{s[8], s[9], s[10]};
    auto cross = [](const Vec3& a, const Vec3& c) {
        return Vec3{a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2], a[0] * c[1] - a[1] * c[0]};
    };
    const Vec3 k0 = cross(c1, c2), k1 = cross(c2, c0), k2 = cross(c0, c1);
    b.det = c0[0] * k0[0] + c0[1] * k0[1] + c0[2] * k0[2];
    const double sign = b.det < 0 ? -1.0 : 1.0;
    for (int r = 0; r < 3; ++r) {
        b.cof[0 * 3 + r] = sign * k0[r];
        b.cof[1 * 3 + r] = sign * k1[r];
        b.cof[2 * 3 + r] = sign * k2[r];
    }
    return b;
}

Vec3 linear(const Mat4& m, const float* v) {
    const double x = v[0], y = v[1], z = v[2];
    return {m[0] * x + m[4] * y + m[8] * z, m[1] * x + m[5] * y + m[9] * z, m[2] * x + m[6] * y + m[10] * z};
}
Vec3 cofactor(const std::array<double, 9>& k, const float* v) {
    const double x = v[0], y = v[1], z = v[2];
    return {k[0] * x + k[3] * y + k[6] * z, k[1] * x + k[4] * y + k[7] * z, k[2] * x + k[5] * y + k[8] * z};
}
float finite_or_zero(double v) {
    const auto f = static_cast<float>(v);
    return std::isfinite(f) ? f : 0.0f;
}
void store_unit(const Vec3& v, const Vec3& fallback, float* out) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const Vec3 u = len > 0 && std::isfinite(len) ? Vec3{v[0] / len, v[1] / len, v[2] / len} : fallback;
    for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(u[i]);
}

struct SkinBaker {
    const Document& in;
    Document& out;
    const Options& options;
    diag::Reporter& reporter;
    std::vector<Mat4> world;
    std::vector<unsigned char> data;  // the new buffer
    int buffer = -1;
    std::map<int, std::vector<Mat4>> joint_matrices;  // skin -> J[j]
    bool failed = false;

    void error(const char* code, const std::string& ptr, const std::string& message) {
        reporter.error(code, in.file, ptr, message);
        failed = true;
    }

    // A new FLOAT accessor of `comps` components over `values`; returns its index.
    int add_accessor(const std::vector<float>& values, std::uint32_t comps, bool bounds) {
        const std::size_t at = (data.size() + 3) / 4 * 4;
        data.resize(at + values.size() * 4);
        if (!values.empty()) std::memcpy(data.data() + at, values.data(), values.size() * 4);
        tinygltf::BufferView bv;
        bv.buffer = buffer;
        bv.byteOffset = at;
        bv.byteLength = values.size() * 4;
        out.model.bufferViews.push_back(bv);
        tinygltf::Accessor a;
        a.bufferView = static_cast<int>(out.model.bufferViews.size() - 1);
        a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.count = comps == 0 ? 0 : values.size() / comps;
        a.type = comps == 4 ? TINYGLTF_TYPE_VEC4 : comps == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
        if (bounds && a.count > 0) {
            a.minValues.assign(comps, INFINITY);
            a.maxValues.assign(comps, -INFINITY);
            for (std::size_t i = 0; i < values.size(); ++i) {
                a.minValues[i % comps] = std::min<double>(a.minValues[i % comps], values[i]);
                a.maxValues[i % comps] = std::max<double>(a.maxValues[i % comps], values[i]);
            }
        }
        out.model.accessors.push_back(a);
        return static_cast<int>(out.model.accessors.size() - 1);
    }

    // J[j] of skin `s`, or nullptr after an error.
    const std::vector<Mat4>* joints_of(int s) {
        const auto found = joint_matrices.find(s);
        if (found != joint_matrices.end()) return &found->second;
        const auto& skin = in.model.skins[static_cast<std::size_t>(s)];
        const std::string ptr = "/skins/" + std::to_string(s);
        std::vector<Mat4> j(skin.joints.size(), kIdentity);
        std::vector<float> ibm;
        if (skin.inverseBindMatrices >= 0) {
            auto read = read_accessor(in, skin.inverseBindMatrices, ptr + "/inverseBindMatrices");
            if (!read) {
                reporter.add(read.error());
                failed = true;
                return nullptr;
            }
            if (read->components != 16 || read->count < skin.joints.size()) {
                error("InvalidInverseBindMatrices", ptr + "/inverseBindMatrices",
                      "accessor " + std::to_string(skin.inverseBindMatrices) + " has " + std::to_string(read->count) +
                          " elements of " + std::to_string(read->components) + " components, but the skin needs " +
                          std::to_string(skin.joints.size()) + " MAT4");
                return nullptr;
            }
            for (float v : read->values) {
                if (!std::isfinite(v)) {
                    error("InvalidInverseBindMatrices", ptr + "/inverseBindMatrices",
                          "accessor " + std::to_string(skin.inverseBindMatrices) + " holds NaN or infinity");
                    return nullptr;
                }
            }
            ibm = std::move(read->values);
        }
        for (std::size_t k = 0; k < skin.joints.size(); ++k) {
            const int node = skin.joints[k];
            if (node < 0 || static_cast<std::size_t>(node) >= in.model.nodes.size()) {
                error("UNRESOLVED_REFERENCE", ptr + "/joints/" + std::to_string(k),
                      "is " + std::to_string(node) + ", but the asset has " + std::to_string(in.model.nodes.size()) +
                          " nodes");
                return nullptr;
            }
            Mat4 inv = kIdentity;
            if (!ibm.empty())
                for (std::size_t e = 0; e < 16; ++e) inv[e] = ibm[k * 16 + e];
            j[k] = multiply(world[static_cast<std::size_t>(node)], inv);
        }
        return &joint_matrices.emplace(s, std::move(j)).first->second;
    }

    // Reads attribute `name` of `attrs` (empty when absent); false after an error.
    bool read_attr(const std::map<std::string, int>& attrs, const std::string& name, const std::string& ptr,
                   AccessorData& outd) {
        const auto it = attrs.find(name);
        if (it == attrs.end()) return true;
        auto read = read_accessor(in, it->second, ptr + "/" + name);
        if (!read) {
            reporter.add(read.error());
            failed = true;
            return false;
        }
        outd = std::move(*read);
        return true;
    }

    // The blended matrix of every vertex of primitive `prim` (skin `s`), or false after an error.
    bool blends(const tinygltf::Primitive& prim, const std::string& ptr, std::uint32_t count,
                const std::vector<Mat4>& joints, std::vector<Blend>& result) {
        std::vector<AccessorData> js, ws;
        for (int set = 0;; ++set) {
            const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
            if (prim.attributes.count(jn) == 0 || prim.attributes.count(wn) == 0) break;
            AccessorData jd, wd;
            if (!read_attr(prim.attributes, jn, ptr + "/attributes", jd) ||
                !read_attr(prim.attributes, wn, ptr + "/attributes", wd))
                return false;
            for (const auto* d : {&jd, &wd}) {
                if (d->count != count || d->components != 4) {
                    error("MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", ptr + "/attributes/" + (d == &jd ? jn : wn),
                          "has " + std::to_string(d->count) + " elements of " + std::to_string(d->components) +
                              " components, but POSITION has " + std::to_string(count) + " (VEC4 needed)");
                    return false;
                }
            }
            js.push_back(std::move(jd));
            ws.push_back(std::move(wd));
        }
        result.assign(count, Blend{});
        if (js.empty()) {
            reporter.warning("SkinWithoutJoints", in.file, ptr + "/attributes",
                             "the primitive of a skinned mesh has no JOINTS_0 / WEIGHTS_0; its vertices are kept");
            for (auto& b : result) b = blend_of(kIdentity);
            return true;
        }
        for (std::uint32_t v = 0; v < count; ++v) {
            double sum = 0;
            for (const auto& w : ws)
                for (int c = 0; c < 4; ++c) {
                    const float x = w.values[std::size_t{v} * 4 + c];
                    if (std::isfinite(x) && x > 0) sum += x;
                }
            Mat4 s{};
            for (std::size_t set = 0; set < js.size(); ++set) {
                for (int c = 0; c < 4; ++c) {
                    const float x = ws[set].values[std::size_t{v} * 4 + c];
                    double w = std::isfinite(x) && x > 0 ? x / sum : 0.0;
                    if (sum == 0) w = set == 0 && c == 0 ? 1.0 : 0.0;
                    if (w == 0) continue;
                    const float jf = js[set].values[std::size_t{v} * 4 + c];
                    if (!(jf >= 0) || static_cast<double>(jf) >= static_cast<double>(joints.size()) ||
                        std::floor(jf) != jf) {
                        const auto acc = prim.attributes.at("JOINTS_" + std::to_string(set));
                        error("ACCESSOR_JOINTS_INDEX_OOB", "/accessors/" + std::to_string(acc),
                              "vertex " + std::to_string(v) + " names joint " + std::to_string(jf) +
                                  " with a non-zero weight, but the skin has " + std::to_string(joints.size()) +
                                  " joints");
                        return false;
                    }
                    const Mat4& jm = joints[static_cast<std::size_t>(jf)];
                    for (int e = 0; e < 16; ++e) s[e] += w * jm[e];
                }
            }
            result[v] = blend_of(s);
        }
        return true;
    }

    // A baked copy of mesh `mesh` under skin `s`, appended to out.model.meshes; -1 after an error.
    int bake_mesh(int mesh, int s) {
        const std::vector<Mat4>* joints = joints_of(s);
        if (joints == nullptr) return -1;
        tinygltf::Mesh baked = in.model.meshes[static_cast<std::size_t>(mesh)];
        for (std::size_t p = 0; p < baked.primitives.size(); ++p) {
            auto& prim = baked.primitives[p];
            const std::string ptr = "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p);
            AccessorData pos, nrm, tan;
            if (prim.attributes.count("POSITION") == 0) continue;  // the reader skips it with a warning
            if (!read_attr(prim.attributes, "POSITION", ptr + "/attributes", pos) ||
                !read_attr(prim.attributes, "NORMAL", ptr + "/attributes", nrm) ||
                !read_attr(prim.attributes, "TANGENT", ptr + "/attributes", tan))
                return -1;
            if (pos.components != 3 || (!nrm.values.empty() && (nrm.components != 3 || nrm.count != pos.count)) ||
                (!tan.values.empty() && (tan.components != 4 || tan.count != pos.count)))
                continue;  // the primitive reader reports the malformed attribute
            std::vector<Blend> b;
            if (!blends(prim, ptr, pos.count, *joints, b)) return -1;
            std::vector<float> p3(pos.values.size()), n3(nrm.values.size()), t4(tan.values.size());
            for (std::size_t v = 0; v < pos.count; ++v) {
                const Mat4& m = b[v].s;
                const Vec3 l = linear(m, &pos.values[v * 3]);
                for (int c = 0; c < 3; ++c) p3[v * 3 + c] = finite_or_zero(l[c] + m[12 + c]);
                Vec3 wn{0, 0, 1};
                if (!n3.empty()) {
                    store_unit(cofactor(b[v].cof, &nrm.values[v * 3]), {0, 0, 1}, &n3[v * 3]);
                    wn = {n3[v * 3], n3[v * 3 + 1], n3[v * 3 + 2]};
                }
                if (!t4.empty()) {
                    const Vec3 fallback = std::abs(wn[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
                    store_unit(linear(m, &tan.values[v * 4]), fallback, &t4[v * 4]);
                    t4[v * 4 + 3] = (tan.values[v * 4 + 3] < 0) != (b[v].det < 0) ? -1.0f : 1.0f;
                }
            }
            prim.attributes["POSITION"] = add_accessor(p3, 3, true);
            if (!n3.empty()) prim.attributes["NORMAL"] = add_accessor(n3, 3, false);
            if (!t4.empty()) prim.attributes["TANGENT"] = add_accessor(t4, 4, false);
            for (auto it = prim.attributes.begin(); it != prim.attributes.end();) {
                const bool skinning = it->first.rfind("JOINTS_", 0) == 0 || it->first.rfind("WEIGHTS_", 0) == 0;
                it = skinning ? prim.attributes.erase(it) : std::next(it);
            }
            for (std::size_t t = 0; t < prim.targets.size(); ++t) {
                for (auto& [name, acc] : prim.targets[t]) {
                    if (name != "POSITION" && name != "NORMAL" && name != "TANGENT") continue;
                    auto read = read_accessor(in, acc, ptr + "/targets/" + std::to_string(t) + "/" + name);
                    if (!read) {
                        reporter.add(read.error());
                        failed = true;
                        return -1;
                    }
                    if (read->components != 3 || read->count != pos.count) continue;  // the morph reader reports it
                    std::vector<float> d(read->values.size());
                    for (std::size_t v = 0; v < pos.count; ++v) {
                        const float* x = &read->values[v * 3];
                        Vec3 r;
                        if (name == "NORMAL") {
                            // A^-T d = cof(A) d / det(A); cof(A) alone when A is singular.
                            const double det = std::abs(b[v].det);
                            r = cofactor(b[v].cof, x);
                            if (det > 1e-12)
                                for (auto& c : r) c /= det;
                        } else {
                            r = linear(b[v].s, x);
                        }
                        for (int c = 0; c < 3; ++c) d[v * 3 + c] = finite_or_zero(r[c]);
                    }
                    acc = add_accessor(d, 3, name == "POSITION");
                }
            }
        }
        out.model.meshes.push_back(std::move(baked));
        return static_cast<int>(out.model.meshes.size() - 1);
    }
};

}  // namespace

void report_ignored_animations(const Document& doc, const Options& options, diag::Reporter& reporter) {
    for (std::size_t i = 0; i < doc.model.animations.size(); ++i) {
        const auto& a = doc.model.animations[i];
        const std::string what = "animation" + (a.name.empty() ? std::string() : " \"" + a.name + "\"") + " (" +
                                 std::to_string(a.channels.size()) +
                                 " channels) is not compiled: vmesh stores "
                                 "no animation, the rest pose is kept";
        if (options.strict) {
            reporter.error("AnimationIgnored", doc.file, "/animations/" + std::to_string(i), what + " (--strict)");
        } else {
            reporter.warning("AnimationIgnored", doc.file, "/animations/" + std::to_string(i), what);
        }
    }
}

std::optional<Document> bake_skins(const Document& doc, const Options& options, diag::Reporter& reporter) {
    std::vector<int> skinned;
    for (const Placement& pl : scene_placements(doc.model)) {
        const auto& n = doc.model.nodes[static_cast<std::size_t>(pl.node)];
        if (n.skin >= 0 && n.mesh >= 0) skinned.push_back(pl.node);
    }
    if (skinned.empty()) return std::nullopt;
    std::optional<Document> out = doc;
    SkinBaker baker{
        doc, *out, options, reporter, world_matrices(doc.model), {}, static_cast<int>(doc.model.buffers.size()),
        {},  false};
    std::map<std::pair<int, int>, int> baked;  // (mesh, skin) -> baked mesh
    const int scene = chosen_scene(doc.model);
    for (int node : skinned) {
        const auto& n = doc.model.nodes[static_cast<std::size_t>(node)];
        const std::string ptr = "/nodes/" + std::to_string(node) + "/skin";
        if (static_cast<std::size_t>(n.skin) >= doc.model.skins.size()) {
            baker.error("UNRESOLVED_REFERENCE", ptr,
                        "is " + std::to_string(n.skin) + ", but the asset has " +
                            std::to_string(doc.model.skins.size()) + " skins");
            continue;
        }
        const std::string what =
            "the skinned mesh is baked in its rest pose (joint world matrices x inverse "
            "bind matrices); the node's own transform is ignored, as glTF specifies";
        if (options.strict) {
            reporter.error("SkinBaked", doc.file, ptr, what + " (--strict: vmesh has no skinning)");
            baker.failed = true;
            continue;
        }
        reporter.warning("SkinBaked", doc.file, ptr, what);
        auto it = baked.find({n.mesh, n.skin});
        if (it == baked.end())
            it = baked.emplace(std::make_pair(n.mesh, n.skin), baker.bake_mesh(n.mesh, n.skin)).first;
        if (it->second < 0) continue;
        tinygltf::Node placed = n;
        placed.matrix.clear();
        placed.translation.clear();
        placed.rotation.clear();
        placed.scale.clear();
        placed.children.clear();
        placed.skin = -1;
        placed.mesh = it->second;
        if (placed.name.empty()) placed.name = doc.model.meshes[static_cast<std::size_t>(n.mesh)].name;
        auto& original = out->model.nodes[static_cast<std::size_t>(node)];
        original.mesh = -1;
        original.skin = -1;
        out->model.nodes.push_back(std::move(placed));
        if (scene >= 0)
            out->model.scenes[static_cast<std::size_t>(scene)].nodes.push_back(
                static_cast<int>(out->model.nodes.size() - 1));
    }
    if (baker.failed) return std::nullopt;
    tinygltf::Buffer buffer;
    buffer.name = "skins baked";
    buffer.data = std::move(baker.data);
    out->model.buffers.push_back(std::move(buffer));
    return out;
}

}  // namespace verve::gl_asset_gen
