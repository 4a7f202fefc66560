// The data checks of skins: inverse bind matrices (an affine matrix: last row 0, 0, 0, 1) and the
// influences of every vertex a skinned node draws, over all of its JOINTS_n / WEIGHTS_n sets at
// once (a joint in range of the skin, used once per vertex, weights summing to 1). The rules and
// messages are glTF-Validator's (ISSUES.md: ACCESSOR_INVALID_IBM, ACCESSOR_JOINTS_*,
// ACCESSOR_WEIGHTS_NON_NORMALIZED; fixtures skin_data/invalid_ibm.gltf and
// mesh_data/joints_weights_complex.gltf). Each accessor is read once, in its stored type.
#include <algorithm>
#include <cmath>
#include <map>

#include <tbb/parallel_for.h>
#include <tiny_gltf.h>

#include "validate_elements.h"

namespace verve::gl_asset_gen::validation {
namespace {

// Issues reported per primitive at most (a corrupt buffer can hold millions).
constexpr std::size_t kMaxPerPrimitive = 10000;

// Vertices read per block: the sets of one block fit in the cache, and memory stays bounded
// whatever the vertex count.
constexpr std::uint64_t kBlock = 4096;

// The 4 components of elements [first, first + n) of a VEC4 accessor into `out`, in one typed
// pass: stored values for joints (raw), as the shader sees them for weights (normalized).
template <class T>
void read_vec4(const AccessorView& v, std::uint64_t first, std::uint64_t n, bool raw, std::vector<T>& out) {
    out.resize(n * 4);
    with_elements(v, [&](const auto& el) {
        for (std::uint64_t e = 0; e < n; ++e) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                const Component x = el.at(first + e, c);
                out[e * 4 + c] = static_cast<T>(raw ? x.raw : x.value);
            }
        }
    });
}

void check_one(const Influences& inf, const std::vector<const AccessorView*>& joints,
               const std::vector<const AccessorView*>& weights, Issues& issues) {
    std::uint64_t count = UINT64_MAX;
    for (const auto* v : joints) count = std::min(count, v->count);
    for (const auto* v : weights) count = std::min(count, v->count);
    const std::size_t sets = joints.size();
    std::vector<std::vector<std::uint32_t>> j(sets);
    std::vector<std::vector<float>> w(sets);
    std::vector<std::uint32_t> seen;  // the joints a vertex uses so far
    for (std::uint64_t e = 0; e < count && issues.list().size() < kMaxPerPrimitive; ++e) {
        const std::uint64_t block = e % kBlock;  // e's place in the block j and w hold
        if (block == 0) {
            for (std::size_t i = 0; i < sets; ++i) {
                read_vec4(*joints[i], e, std::min(kBlock, count - e), true, j[i]);
                read_vec4(*weights[i], e, std::min(kBlock, count - e), false, w[i]);
            }
        }
        seen.clear();
        float sum = 0;
        double threshold = 0;
        for (std::uint32_t c = 0; c < 4; ++c) {
            const std::uint64_t index = e * 4 + c;
            for (std::size_t i = 0; i < sets; ++i) {
                const std::uint32_t joint = j[i][block * 4 + c];
                const float weight = w[i][block * 4 + c];
                const auto where = [&] {
                    return " at index " + std::to_string(index) + " (component index " + std::to_string(c) + ")";
                };
                if (joint > inf.max_joint) {
                    issues.add("ACCESSOR_JOINTS_INDEX_OOB", inf.joints_pointer[i],
                               "Joints accessor element" + where() + " has value " + std::to_string(joint) +
                                   " that is greater than the maximum joint index (" + std::to_string(inf.max_joint) +
                                   ") set by skin " + std::to_string(inf.skin) + ".");
                    continue;
                }
                if (weight == 0) {
                    if (joint != 0) {
                        issues.add("ACCESSOR_JOINTS_USED_ZERO_WEIGHT", inf.joints_pointer[i],
                                   "Joints accessor element" + where() +
                                       " is used with zero weight but has non-zero value (" + std::to_string(joint) +
                                       ").");
                    }
                    continue;
                }
                const bool unique = std::find(seen.begin(), seen.end(), joint) == seen.end();
                if (unique) {
                    seen.push_back(joint);
                } else {
                    issues.add("ACCESSOR_JOINTS_INDEX_DUPLICATE", inf.joints_pointer[i],
                               "Joints accessor element" + where() + " has value " + std::to_string(joint) +
                                   " that is already in use for the vertex.");
                }
                // A negative weight is ACCESSOR_WEIGHTS_NEGATIVE (the Weights use in
                // validate_accessor_data.cpp) and left out of the sum, as glTF-Validator does.
                if (weight > 0 && unique) {
                    sum += weight;  // in float, with one rounding step of slack per weight
                    threshold += 2e-7;
                }
            }
        }
        if (std::fabs(static_cast<double>(sum) - 1.0) > threshold) {
            for (std::size_t i = 0; i < sets; ++i) {
                issues.add("ACCESSOR_WEIGHTS_NON_NORMALIZED", inf.weights_pointer[i],
                           "Weights accessor elements (at indices " + std::to_string(e * 4) + ".." +
                               std::to_string(e * 4 + 3) + ") have non-normalized sum: " + num(sum) + ".");
            }
        }
    }
}

// One primitive's sets (accessor indices of JOINTS_n and WEIGHTS_n, n = 0.. while both exist),
// merged into `by_primitive` under the skin with the fewest joints.
void add(std::map<std::pair<std::size_t, std::size_t>, Influences>& by_primitive, std::size_t mesh, std::size_t prim,
         const std::string& pointer, const std::vector<std::pair<std::size_t, std::size_t>>& sets, std::size_t skin,
         std::size_t joint_count) {
    if (sets.empty() || joint_count == 0) return;
    const auto [it, fresh] = by_primitive.try_emplace({mesh, prim});
    Influences& inf = it->second;
    if (fresh) {
        for (std::size_t n = 0; n < sets.size(); ++n) {
            inf.joints.push_back(sets[n].first);
            inf.weights.push_back(sets[n].second);
            inf.joints_pointer.push_back(pointer + "/attributes/JOINTS_" + std::to_string(n));
            inf.weights_pointer.push_back(pointer + "/attributes/WEIGHTS_" + std::to_string(n));
        }
    }
    if (fresh || joint_count - 1 < inf.max_joint) {
        inf.max_joint = joint_count - 1;
        inf.skin = skin;
    }
}

std::vector<Influences> values(std::map<std::pair<std::size_t, std::size_t>, Influences>& by_primitive) {
    std::vector<Influences> out;
    for (auto& [key, inf] : by_primitive) out.push_back(std::move(inf));
    return out;
}

}  // namespace

void check_inverse_bind_matrices(const AccessorView& v, const AccessorUse& u, Issues& issues) {
    if (v.component_type != 5126 || v.components != 16 || v.data == nullptr) return;
    const Elements<float> el(v);
    std::size_t reported = 0;
    for (std::uint64_t e = 0; e < v.count && reported < kMaxPerPrimitive; ++e) {
        // Column-major: components 3, 7, 11, 15 are the last row.
        for (std::uint32_t c = 3; c < 16; c += 4) {
            const double x = el.at(e, c).value;
            if (x == (c == 15 ? 1.0 : 0.0)) continue;
            issues.add("ACCESSOR_INVALID_IBM", u.pointer,
                       "Matrix element at index " + std::to_string(e * 16 + c) + " (component index " +
                           std::to_string(c) + ") contains invalid value: " + num(x) + ".");
            ++reported;
        }
    }
}

std::vector<Influences> influences_of(const json& root) {
    std::map<std::pair<std::size_t, std::size_t>, Influences> by_primitive;
    if (collection_size(root, "skins") == 0) return {};
    for_each_object(root, "nodes", [&](const json& node, const std::string&, std::size_t) {
        // SIZE_MAX: no index (element() finds nothing there).
        const std::size_t mi = node.contains("mesh") ? as_index(node["mesh"]).value_or(SIZE_MAX) : SIZE_MAX;
        const std::size_t si = node.contains("skin") ? as_index(node["skin"]).value_or(SIZE_MAX) : SIZE_MAX;
        const json* mesh = element(root, "meshes", mi);
        const json* skin = element(root, "skins", si);
        const json* joints = skin ? array_at(*skin, "joints") : nullptr;
        const json* prims = mesh ? array_at(*mesh, "primitives") : nullptr;
        if (!joints || !prims) return;
        for (std::size_t k = 0; k < prims->size(); ++k) {
            const json* attrs = (*prims)[k].is_object() ? object_at((*prims)[k], "attributes") : nullptr;
            if (!attrs) continue;
            std::vector<std::pair<std::size_t, std::size_t>> sets;
            for (std::size_t n = 0;; ++n) {
                const auto j = attrs->find("JOINTS_" + std::to_string(n));
                const auto w = attrs->find("WEIGHTS_" + std::to_string(n));
                if (j == attrs->end() || w == attrs->end() || !as_index(*j) || !as_index(*w)) break;
                sets.emplace_back(*as_index(*j), *as_index(*w));
            }
            add(by_primitive, mi, k, "/meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(k), sets, si,
                joints->size());
        }
    });
    return values(by_primitive);
}

std::vector<Influences> influences_of(const tinygltf::Model& m) {
    std::map<std::pair<std::size_t, std::size_t>, Influences> by_primitive;
    for (const auto& node : m.nodes) {
        if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= m.meshes.size() || node.skin < 0 ||
            static_cast<std::size_t>(node.skin) >= m.skins.size())
            continue;
        const auto mi = static_cast<std::size_t>(node.mesh);
        const auto& prims = m.meshes[mi].primitives;
        for (std::size_t k = 0; k < prims.size(); ++k) {
            std::vector<std::pair<std::size_t, std::size_t>> sets;
            for (std::size_t n = 0;; ++n) {
                const auto j = prims[k].attributes.find("JOINTS_" + std::to_string(n));
                const auto w = prims[k].attributes.find("WEIGHTS_" + std::to_string(n));
                if (j == prims[k].attributes.end() || w == prims[k].attributes.end() || j->second < 0 || w->second < 0)
                    break;
                sets.emplace_back(static_cast<std::size_t>(j->second), static_cast<std::size_t>(w->second));
            }
            add(by_primitive, mi, k, "/meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(k), sets,
                static_cast<std::size_t>(node.skin), m.skins[static_cast<std::size_t>(node.skin)].joints.size());
        }
    }
    return values(by_primitive);
}

void check_influences(const std::vector<AccessorView>& views, const std::vector<Influences>& influences,
                      Issues& issues) {
    if (influences.empty()) return;
    std::map<std::size_t, const AccessorView*> by_index;
    for (const auto& v : views) by_index[v.index] = &v;
    // Per primitive in parallel, into its own list; the lists are appended in order (the report
    // does not depend on the thread count).
    std::vector<Issues> per(influences.size(), Issues(issues.file()));
    tbb::parallel_for(std::size_t{0}, influences.size(), [&](std::size_t p) {
        const Influences& inf = influences[p];
        std::vector<const AccessorView*> joints, weights;
        for (std::size_t i = 0; i < inf.joints.size(); ++i) {
            const auto j = by_index.find(inf.joints[i]);
            const auto w = by_index.find(inf.weights[i]);
            if (j == by_index.end() || w == by_index.end()) return;
            const AccessorView* jv = j->second;
            const AccessorView* wv = w->second;
            // The formats MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT allows; others are not read.
            if (jv->data == nullptr || wv->data == nullptr || jv->components != 4 || wv->components != 4 ||
                (jv->component_type != 5121 && jv->component_type != 5123))
                return;
            joints.push_back(jv);
            weights.push_back(wv);
        }
        check_one(inf, joints, weights, per[p]);
    });
    for (auto& l : per) {
        for (auto& d : l.list()) issues.list().push_back(std::move(d));
    }
}

}  // namespace verve::gl_asset_gen::validation
