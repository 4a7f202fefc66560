// Index references between top-level objects, the node graph, scenes, node transforms, mesh
// primitives (attribute names, formats, counts, morph targets) and what materials ask of the
// primitives that use them (texture coordinate sets), and the asset version.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

std::string singular(std::string_view collection) {
    if (collection == "meshes") return "mesh";
    std::string s(collection);
    if (!s.empty() && s.back() == 's') s.pop_back();
    return s;
}

struct Refs {
    Context& ctx;
    const json& root;

    // The index at `owner[key]`, checked against root[collection] (or `size` when given).
    std::optional<std::size_t> ref(const json& owner, const char* key, const std::string& owner_ptr,
                                   std::string_view collection, std::optional<std::size_t> size = std::nullopt) {
        const auto it = owner.find(key);
        if (it == owner.end()) return std::nullopt;
        return ref_value(*it, child(owner_ptr, key), collection, size);
    }

    std::optional<std::size_t> ref_value(const json& v, const std::string& p, std::string_view collection,
                                         std::optional<std::size_t> size = std::nullopt) {
        const auto i = as_index(v);
        if (!i) return std::nullopt;  // a schema error, reported there
        const std::size_t n = size ? *size : collection_size(root, collection);
        if (*i >= n) {
            ctx.issues.add("UNRESOLVED_REFERENCE", p,
                           "is " + std::to_string(*i) + ", but the asset has " + std::to_string(n) + " " +
                               (n == 1 ? singular(collection) : std::string(collection)));
            return std::nullopt;
        }
        return i;
    }

    template <class F>
    void each(std::string_view collection, F&& f) {
        for_each_object(root, collection, f);
    }

    static const json* obj(const json& o, const char* key) { return object_at(o, key); }
    static const json* arr(const json& o, const char* key) { return array_at(o, key); }

    // Every textureInfo of a material whose texture resolves: pointer, and the set it samples.
    void texture_infos(const json& material, const std::string& p,
                       std::vector<std::pair<std::string, std::size_t>>& out) {
        for (const auto& b : texture_bindings(material, p)) {
            if (ref(*b.info, "index", b.pointer, "textures")) out.emplace_back(b.pointer, b.set);
        }
    }

    void simple() {
        if (root.contains("scene")) ref(root, "scene", "", "scenes");
        each("scenes", [&](const json& s, const std::string& p, std::size_t) {
            if (const json* n = arr(s, "nodes")) {
                for (std::size_t k = 0; k < n->size(); ++k) ref_value((*n)[k], child(child(p, "nodes"), k), "nodes");
            }
        });
        const json* rext = obj(root, "extensions");
        const json* lights_ext = rext ? obj(*rext, "KHR_lights_punctual") : nullptr;
        const json* variants_ext = rext ? obj(*rext, "KHR_materials_variants") : nullptr;
        const std::size_t lights = lights_ext && arr(*lights_ext, "lights") ? (*lights_ext)["lights"].size() : 0;
        const std::size_t variants =
            variants_ext && arr(*variants_ext, "variants") ? (*variants_ext)["variants"].size() : 0;
        each("nodes", [&](const json& n, const std::string& p, std::size_t) {
            ref(n, "camera", p, "cameras");
            ref(n, "mesh", p, "meshes");
            ref(n, "skin", p, "skins");
            if (const json* c = arr(n, "children")) {
                for (std::size_t k = 0; k < c->size(); ++k) ref_value((*c)[k], child(child(p, "children"), k), "nodes");
            }
            if (const json* ext = obj(n, "extensions")) {
                const std::string ep = child(p, "extensions");
                if (const json* l = obj(*ext, "KHR_lights_punctual")) {
                    // Without the root extension the dependency is the error (glTF-Validator resolves nothing).
                    if (!lights_ext) {
                        ctx.issues.add("UNSATISFIED_DEPENDENCY", child(ep, "KHR_lights_punctual"),
                                       "Dependency failed. '/extensions/KHR_lights_punctual' must be defined.");
                    } else {
                        ref(*l, "light", child(ep, "KHR_lights_punctual"), "lights", lights);
                    }
                }
                if (const json* inst = obj(*ext, "EXT_mesh_gpu_instancing")) {
                    if (const json* a = obj(*inst, "attributes")) {
                        const std::string ap = child(child(ep, "EXT_mesh_gpu_instancing"), "attributes");
                        for (auto it = a->begin(); it != a->end(); ++it)
                            ref_value(it.value(), child(ap, it.key()), "accessors");
                    }
                }
            }
        });
        each("meshes", [&](const json& m, const std::string& p, std::size_t) {
            const json* prims = arr(m, "primitives");
            if (!prims) return;
            for (std::size_t k = 0; k < prims->size(); ++k) {
                const json& prim = (*prims)[k];
                if (!prim.is_object()) continue;
                const std::string pp = child(child(p, "primitives"), k);
                if (const json* a = obj(prim, "attributes")) {
                    for (auto it = a->begin(); it != a->end(); ++it)
                        ref_value(it.value(), child(child(pp, "attributes"), it.key()), "accessors");
                }
                ref(prim, "indices", pp, "accessors");
                ref(prim, "material", pp, "materials");
                if (const json* t = arr(prim, "targets")) {
                    for (std::size_t ti = 0; ti < t->size(); ++ti) {
                        if (!(*t)[ti].is_object()) continue;
                        for (auto it = (*t)[ti].begin(); it != (*t)[ti].end(); ++it)
                            ref_value(it.value(), child(child(child(pp, "targets"), ti), it.key()), "accessors");
                    }
                }
                const json* ext = obj(prim, "extensions");
                if (!ext) continue;
                const std::string ep = child(pp, "extensions");
                if (const json* d = obj(*ext, "KHR_draco_mesh_compression")) {
                    ref(*d, "bufferView", child(ep, "KHR_draco_mesh_compression"), "bufferViews");
                }
                if (const json* v = obj(*ext, "KHR_materials_variants")) {
                    const std::string vp = child(ep, "KHR_materials_variants");
                    const json* maps = arr(*v, "mappings");
                    for (std::size_t mi = 0; maps && mi < maps->size(); ++mi) {
                        const json& mapping = (*maps)[mi];
                        if (!mapping.is_object()) continue;
                        const std::string mp = child(child(vp, "mappings"), mi);
                        if (!variants_ext) {
                            ctx.issues.add("UNSATISFIED_DEPENDENCY", mp,
                                           "Dependency failed. '/extensions/KHR_materials_variants' must be defined.");
                        }
                        ref(mapping, "material", mp, "materials");
                        if (const json* vs = variants_ext ? arr(mapping, "variants") : nullptr) {
                            for (std::size_t vi = 0; vi < vs->size(); ++vi)
                                ref_value((*vs)[vi], child(child(mp, "variants"), vi), "variants", variants);
                        }
                    }
                }
            }
        });
        each("materials", [&](const json& m, const std::string& p, std::size_t) {
            std::vector<std::pair<std::string, std::size_t>> infos;
            texture_infos(m, p, infos);
        });
        each("textures", [&](const json& t, const std::string& p, std::size_t) {
            ref(t, "sampler", p, "samplers");
            ref(t, "source", p, "images");
            if (const json* ext = obj(t, "extensions")) {
                for (const char* name : {"EXT_texture_webp", "KHR_texture_basisu", "EXT_texture_avif"}) {
                    if (const json* e = obj(*ext, name))
                        ref(*e, "source", child(child(p, "extensions"), name), "images");
                }
            }
        });
        each("images",
             [&](const json& im, const std::string& p, std::size_t) { ref(im, "bufferView", p, "bufferViews"); });
        each("accessors", [&](const json& a, const std::string& p, std::size_t) {
            ref(a, "bufferView", p, "bufferViews");
            if (const json* s = obj(a, "sparse")) {
                const std::string sp = child(p, "sparse");
                if (const json* i = obj(*s, "indices")) ref(*i, "bufferView", child(sp, "indices"), "bufferViews");
                if (const json* v = obj(*s, "values")) ref(*v, "bufferView", child(sp, "values"), "bufferViews");
            }
        });
        each("bufferViews", [&](const json& v, const std::string& p, std::size_t) {
            ref(v, "buffer", p, "buffers");
            if (const json* ext = obj(v, "extensions")) {
                for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
                    if (const json* e = obj(*ext, name))
                        ref(*e, "buffer", child(child(p, "extensions"), name), "buffers");
                }
            }
        });
        each("skins", [&](const json& s, const std::string& p, std::size_t) {
            ref(s, "inverseBindMatrices", p, "accessors");
            ref(s, "skeleton", p, "nodes");
            if (const json* j = arr(s, "joints")) {
                for (std::size_t k = 0; k < j->size(); ++k) ref_value((*j)[k], child(child(p, "joints"), k), "nodes");
            }
        });
        each("animations", [&](const json& a, const std::string& p, std::size_t) {
            const json* samplers = arr(a, "samplers");
            const std::size_t ns = samplers ? samplers->size() : 0;
            if (const json* ch = arr(a, "channels")) {
                for (std::size_t c = 0; c < ch->size(); ++c) {
                    if (!(*ch)[c].is_object()) continue;
                    const std::string cp = child(child(p, "channels"), c);
                    ref((*ch)[c], "sampler", cp, "samplers", ns);
                    if (const json* t = obj((*ch)[c], "target")) ref(*t, "node", child(cp, "target"), "nodes");
                }
            }
            for (std::size_t s = 0; samplers && s < samplers->size(); ++s) {
                if (!(*samplers)[s].is_object()) continue;
                const std::string sp = child(child(p, "samplers"), s);
                ref((*samplers)[s], "input", sp, "accessors");
                ref((*samplers)[s], "output", sp, "accessors");
            }
        });
    }

    // A forest: one parent per node, no loops, scenes list roots.
    void node_graph() {
        const std::size_t n = collection_size(root, "nodes");
        std::vector<std::optional<std::size_t>> parent(n);
        each("nodes", [&](const json& node, const std::string& p, std::size_t i) {
            const json* c = arr(node, "children");
            for (std::size_t k = 0; c && k < c->size(); ++k) {
                const auto ci = as_index((*c)[k]);
                if (!ci || *ci >= n) continue;
                if (parent[*ci]) {
                    ctx.issues.add("NODE_PARENT_OVERRIDE", child(child(p, "children"), k),
                                   "Value overrides parent of node " + std::to_string(*ci) + ".");
                } else {
                    parent[*ci] = i;
                }
            }
        });
        // The nodes on a cycle of children links (every link, overriding ones too, as
        // glTF-Validator follows them): the strongly connected components of more than one node, or
        // of one node that is its own child (Tarjan's algorithm, iterative: O(nodes + links)).
        std::vector<std::vector<std::size_t>> children(n);
        each("nodes", [&](const json& node, const std::string&, std::size_t i) {
            const json* c = arr(node, "children");
            for (std::size_t k = 0; c && k < c->size(); ++k) {
                if (const auto ci = as_index((*c)[k]); ci && *ci < n) children[i].push_back(*ci);
            }
        });
        std::vector<bool> looped(n, false);
        {
            constexpr std::size_t kUnvisited = SIZE_MAX;
            std::vector<std::size_t> order(n, kUnvisited), low(n, 0), stack;
            std::vector<bool> on_stack(n, false);
            std::vector<std::pair<std::size_t, std::size_t>> frames;  // (node, next child)
            std::size_t counter = 0;
            for (std::size_t start = 0; start < n; ++start) {
                if (order[start] != kUnvisited) continue;
                frames.push_back({start, 0});
                order[start] = low[start] = counter++;
                stack.push_back(start);
                on_stack[start] = true;
                while (!frames.empty()) {
                    auto& [v, next] = frames.back();
                    if (next < children[v].size()) {
                        const std::size_t w = children[v][next++];
                        if (order[w] == kUnvisited) {
                            order[w] = low[w] = counter++;
                            stack.push_back(w);
                            on_stack[w] = true;
                            frames.push_back({w, 0});
                        } else if (on_stack[w]) {
                            low[v] = std::min(low[v], order[w]);
                        }
                        continue;
                    }
                    const std::size_t done = v;
                    frames.pop_back();
                    if (!frames.empty()) low[frames.back().first] = std::min(low[frames.back().first], low[done]);
                    if (low[done] != order[done]) continue;
                    std::vector<std::size_t> component;
                    std::size_t w = 0;
                    do {
                        w = stack.back();
                        stack.pop_back();
                        on_stack[w] = false;
                        component.push_back(w);
                    } while (w != done);
                    const bool self =
                        std::find(children[done].begin(), children[done].end(), done) != children[done].end();
                    if (component.size() > 1 || self) {
                        for (std::size_t c : component) looped[c] = true;
                    }
                }
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (looped[i]) ctx.issues.add("NODE_LOOP", "/nodes/" + std::to_string(i), "Node is a part of a node loop.");
        }
        each("scenes", [&](const json& s, const std::string& p, std::size_t) {
            const json* nodes = arr(s, "nodes");
            for (std::size_t k = 0; nodes && k < nodes->size(); ++k) {
                const auto ni = as_index((*nodes)[k]);
                if (ni && *ni < n && parent[*ni]) {
                    ctx.issues.add("SCENE_NON_ROOT_NODE", child(child(p, "nodes"), k),
                                   "Node " + std::to_string(*ni) + " is not a root node.");
                }
            }
        });
    }

    std::size_t target_count(std::size_t mesh) {
        const json* m = element(root, "meshes", mesh);
        const json* prims = m ? arr(*m, "primitives") : nullptr;
        if (!prims || prims->empty() || !(*prims)[0].is_object()) return 0;
        const json* t = arr((*prims)[0], "targets");
        return t ? t->size() : 0;
    }

    // A column-major 4x4 matrix that is a translation times a rotation times a scale: last row
    // (0, 0, 0, 1), non-zero columns that are mutually orthogonal (a shear is not TRS).
    static bool trs_decomposable(const double* m) {
        if (m[3] != 0 || m[7] != 0 || m[11] != 0 || m[15] != 1) return false;
        double n[3][3];
        for (int c = 0; c < 3; ++c) {
            const double len =
                std::sqrt(m[4 * c] * m[4 * c] + m[4 * c + 1] * m[4 * c + 1] + m[4 * c + 2] * m[4 * c + 2]);
            if (!(len > 0)) return false;
            for (int r = 0; r < 3; ++r) n[c][r] = m[4 * c + r] / len;
        }
        for (int a = 0; a < 3; ++a) {
            for (int b = a + 1; b < 3; ++b) {
                if (std::fabs(n[a][0] * n[b][0] + n[a][1] * n[b][1] + n[a][2] * n[b][2]) > 1e-4) return false;
            }
        }
        return true;
    }

    void node_transforms() {
        std::vector<bool> joint(collection_size(root, "nodes"), false);
        each("skins", [&](const json& s, const std::string&, std::size_t) {
            if (const json* j = arr(s, "joints")) {
                for (const auto& x : *j) {
                    if (const auto i = as_index(x); i && *i < joint.size()) joint[*i] = true;
                }
            }
        });
        each("nodes", [&](const json& node, const std::string& p, std::size_t i) {
            if (node.contains("matrix") &&
                (node.contains("translation") || node.contains("rotation") || node.contains("scale"))) {
                ctx.issues.add("NODE_MATRIX_TRS", child(p, "matrix"),
                               "A node can have either a matrix or any combination of translation/rotation/scale (TRS) "
                               "properties.");
            }
            if (const json* m = arr(node, "matrix"); m && m->size() == 16) {
                double a[16];
                bool finite = true;
                for (std::size_t k = 0; k < 16; ++k) {
                    a[k] = (*m)[k].is_number() ? (*m)[k].get<double>() : NAN;
                    finite = finite && std::isfinite(a[k]);
                }
                const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
                if (finite && std::equal(a, a + 16, identity)) {
                    ctx.issues.add("NODE_MATRIX_DEFAULT", child(p, "matrix"),
                                   "Do not specify default transform matrix.");
                } else if (finite && !trs_decomposable(a)) {
                    ctx.issues.add("NODE_MATRIX_NON_TRS", child(p, "matrix"), "Matrix must be decomposable to TRS.");
                }
            }
            // Empty: no joint, and no children, mesh or camera that resolves, no extension, no extras.
            const json* ext = obj(node, "extensions");
            const json* children = arr(node, "children");
            const auto resolves = [&](const char* key, std::string_view collection) {
                const auto it = node.find(key);
                const auto k = it != node.end() ? as_index(*it) : std::nullopt;
                return k && *k < collection_size(root, collection);
            };
            const auto extras = node.find("extras");
            if (!joint[i] && !(children && !children->empty()) && !resolves("mesh", "meshes") &&
                !resolves("camera", "cameras") && (!ext || ext->empty()) &&
                (extras == node.end() || extras->is_null())) {
                ctx.issues.add("NODE_EMPTY", p, "Empty node encountered.");
            }
            if (const json* r = arr(node, "rotation"); r && r->size() == 4) {
                double len2 = 0;
                bool numbers = true;
                for (const auto& c : *r) {
                    numbers = numbers && c.is_number();
                    if (c.is_number()) len2 += c.get<double>() * c.get<double>();
                }
                if (numbers && std::isfinite(len2) && std::fabs(std::sqrt(len2) - 1.0) > 5e-6) {
                    ctx.issues.add("ROTATION_NON_UNIT", child(p, "rotation"),
                                   "Rotation quaternion must be normalized.");
                }
            }
            const json* w = arr(node, "weights");
            const auto mesh = node.contains("mesh") ? as_index(node["mesh"]) : std::nullopt;
            if (w && mesh && element(root, "meshes", *mesh)) {
                const std::size_t targets = target_count(*mesh);
                if (w->size() != targets) {
                    ctx.issues.add("NODE_WEIGHTS_INVALID", child(p, "weights"),
                                   "The length of weights array (" + std::to_string(w->size()) +
                                       ") does not match the number of morph targets (" + std::to_string(targets) +
                                       ").");
                }
            }
        });
    }

    static bool indexed_name(const std::string& name, const char* prefix, std::optional<std::size_t>& set) {
        const std::size_t n = std::char_traits<char>::length(prefix);
        if (name.compare(0, n, prefix) != 0) return false;
        const std::string digits = name.substr(n);
        if (digits.empty() || (digits.size() > 1 && digits[0] == '0') || digits.size() > 6) {
            set.reset();
            return true;
        }
        for (char c : digits) {
            if (c < '0' || c > '9') {
                set.reset();
                return true;
            }
        }
        set = std::stoul(digits);
        return true;
    }

    // Whether `name` is a valid attribute semantic; indexed ones set `semantic` and `set`.
    static bool valid_semantic(const std::string& name, bool target, std::string& semantic,
                               std::optional<std::size_t>& set) {
        if (!name.empty() && name[0] == '_') return true;
        if (name == "POSITION" || name == "NORMAL" || name == "TANGENT") return true;
        for (const char* s : {"TEXCOORD", "COLOR", "JOINTS", "WEIGHTS"}) {
            const std::string prefix = std::string(s) + "_";
            if (indexed_name(name, prefix.c_str(), set)) {
                semantic = s;
                if (target && (semantic == "JOINTS" || semantic == "WEIGHTS")) return false;
                return set.has_value();
            }
        }
        return false;
    }

    const json* accessor(const json& v) {
        const auto i = as_index(v);
        return i ? element(root, "accessors", *i) : nullptr;
    }

    // The accessor formats glTF 2.0 section 3.7.2.1 allows per semantic (and KHR_mesh_quantization).
    bool format_ok(const std::string& name, const std::string& semantic, const json& a, bool quantized) {
        const std::string type = get_or(a, "type", std::string());
        const long ct = get_or(a, "componentType", 0L);
        const bool norm = get_or(a, "normalized", false);
        const bool f = ct == 5126 && !norm;
        const bool unorm8_16 = (ct == 5121 || ct == 5123) && norm;
        const bool snorm8_16 = (ct == 5120 || ct == 5122) && norm;
        const bool int8_16 = ct == 5120 || ct == 5121 || ct == 5122 || ct == 5123;
        if (name == "POSITION") return type == "VEC3" && (f || (quantized && int8_16));
        if (name == "NORMAL") return type == "VEC3" && (f || (quantized && snorm8_16));
        if (name == "TANGENT") return type == "VEC4" && (f || (quantized && snorm8_16));
        if (semantic == "TEXCOORD") return type == "VEC2" && (f || unorm8_16 || (quantized && int8_16));
        if (semantic == "COLOR") return (type == "VEC3" || type == "VEC4") && (f || unorm8_16);
        if (semantic == "JOINTS") return type == "VEC4" && (ct == 5121 || ct == 5123) && !norm;
        if (semantic == "WEIGHTS") return type == "VEC4" && (f || unorm8_16 || (quantized && int8_16));
        return true;
    }

    void primitives(bool quantized) {
        each("meshes", [&](const json& m, const std::string& p, std::size_t) {
            const json* prims = arr(m, "primitives");
            if (!prims) return;
            std::optional<std::size_t> targets0;
            for (std::size_t k = 0; k < prims->size(); ++k) {
                const json& prim = (*prims)[k];
                if (!prim.is_object()) continue;
                const std::string pp = child(child(p, "primitives"), k);
                const json* attrs = obj(prim, "attributes");
                const json* targets = arr(prim, "targets");
                const std::size_t nt = targets ? targets->size() : 0;
                // As glTF-Validator: a primitive whose attributes or targets broke the schema
                // (missing, wrong type, empty, non-object targets) is not compared.
                bool comparable = attrs && !attrs->empty() && (!prim.contains("targets") || (targets && nt > 0));
                for (std::size_t t = 0; comparable && t < nt; ++t) comparable = (*targets)[t].is_object();
                if (comparable && !targets0) {
                    targets0 = nt;
                } else if (comparable && *targets0 != nt) {
                    ctx.issues.add("MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT", targets ? child(pp, "targets") : pp,
                                   "All primitives must have the same number of morph targets.");
                }
                if (attrs) attributes(*attrs, child(pp, "attributes"), quantized);
                if (targets && attrs) morph_targets(*targets, *attrs, child(pp, "targets"));
                if (prim.contains("indices")) {
                    if (const json* a = accessor(prim["indices"])) {
                        const long ct = get_or(*a, "componentType", 0L);
                        if (get_or(*a, "type", std::string()) != "SCALAR" || get_or(*a, "normalized", false) ||
                            (ct != 5121 && ct != 5123 && ct != 5125)) {
                            ctx.issues.add(
                                "MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT", child(pp, "indices"),
                                "Invalid indices accessor format '" + accessor_format(*a) +
                                    "'. Must be one of ('{SCALAR, UNSIGNED_BYTE}', '{SCALAR, UNSIGNED_SHORT}', "
                                    "'{SCALAR, UNSIGNED_INT}').");
                        }
                    }
                }
                if (attrs) texcoords_needed(prim, *attrs, pp);
            }
            if (const json* w = arr(m, "weights"); w && targets0 && w->size() != *targets0) {
                ctx.issues.add("MESH_INVALID_WEIGHTS_COUNT", child(p, "weights"),
                               "The length of weights array (" + std::to_string(w->size()) +
                                   ") does not match the number of morph targets (" + std::to_string(*targets0) + ").");
            }
        });
    }

    void attributes(const json& attrs, const std::string& ap, bool quantized) {
        std::map<std::string, std::set<std::size_t>> sets;
        std::optional<std::uint64_t> count;
        bool position = false, normal = false, tangent = false;
        for (const auto& it : attributes_in_order(attrs)) {
            const std::string& name = it.key();
            const std::string p = child(ap, name);
            std::string semantic;
            std::optional<std::size_t> set;
            if (!valid_semantic(name, false, semantic, set)) {
                ctx.issues.add("MESH_PRIMITIVE_INVALID_ATTRIBUTE", p, "Invalid attribute name.");
                continue;
            }
            if (set) sets[semantic].insert(*set);
            position = position || name == "POSITION";
            normal = normal || name == "NORMAL";
            tangent = tangent || name == "TANGENT";
            const json* a = accessor(it.value());
            if (!a) continue;
            if (get_or(*a, "componentType", 0L) == 5125) {
                ctx.issues.add("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_UNSIGNED_INT", p,
                               "Mesh attributes cannot use UNSIGNED_INT component type.");
            } else if (!format_ok(name, semantic, *a, quantized)) {
                ctx.issues.add("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", p,
                               "Invalid accessor format '" + accessor_format(*a) + "' for this attribute semantic.");
            }
            if (name == "POSITION" && (!a->contains("min") || !a->contains("max"))) {
                ctx.issues.add("MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", p,
                               "accessor.min and accessor.max must be defined for POSITION attribute accessor.");
            }
            if (const auto c = a->find("count"); c != a->end() && as_index(*c)) {
                if (!count) {
                    count = *as_index(*c);
                } else if (*count != *as_index(*c)) {
                    ctx.issues.add("MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", p,
                                   "All accessors of the same primitive must have the same count.");
                }
            }
        }
        for (const auto& [semantic, s] : sets) {
            if (!s.empty() && *s.rbegin() + 1 != s.size()) {
                ctx.issues.add("MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY", ap,
                               "Indices for indexed attribute semantic '" + semantic +
                                   "' must start with 0 and be continuous. Total expected indices: " +
                                   std::to_string(*s.rbegin() + 1) +
                                   ", total provided indices: " + std::to_string(s.size()) + ".");
            }
        }
        if (sets["JOINTS"].size() != sets["WEIGHTS"].size()) {
            ctx.issues.add("MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH", ap,
                           "Number of JOINTS attribute semantics (" + std::to_string(sets["JOINTS"].size()) +
                               ") does not match the number of WEIGHTS (" + std::to_string(sets["WEIGHTS"].size()) +
                               ").");
        }
        if (!position) ctx.issues.add("MESH_PRIMITIVE_NO_POSITION", ap, "No POSITION attribute found.");
        if (tangent && !normal) {
            ctx.issues.add("MESH_PRIMITIVE_TANGENT_WITHOUT_NORMAL", child(ap, "TANGENT"),
                           "TANGENT attribute without NORMAL found.");
        }
    }

    void morph_targets(const json& targets, const json& attrs, const std::string& tp) {
        for (std::size_t t = 0; t < targets.size(); ++t) {
            if (!targets[t].is_object()) continue;
            for (auto it = targets[t].begin(); it != targets[t].end(); ++it) {
                const std::string p = child(child(tp, t), it.key());
                std::string semantic;
                std::optional<std::size_t> set;
                if (!valid_semantic(it.key(), true, semantic, set)) {
                    ctx.issues.add("MESH_PRIMITIVE_INVALID_ATTRIBUTE", p, "Invalid attribute name.");
                }
                if (!attrs.contains(it.key())) {
                    ctx.issues.add("MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", p,
                                   "The mesh primitive does not define this attribute semantic.");
                    continue;
                }
                const json* a = accessor(it.value());
                const json* base = accessor(attrs[it.key()]);
                if (a && it.key() == "POSITION" && (!a->contains("min") || !a->contains("max"))) {
                    ctx.issues.add("MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", p,
                                   "accessor.min and accessor.max must be defined for POSITION attribute accessor.");
                }
                if (a && base && a->contains("count") && base->contains("count") && (*a)["count"] != (*base)["count"]) {
                    ctx.issues.add("MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", p,
                                   "Base accessor has different count.");
                }
            }
        }
    }

    // Every texture binding of the primitive's material needs its TEXCOORD_n.
    void texcoords_needed(const json& prim, const json& attrs, const std::string& pp) {
        if (!prim.contains("material")) return;
        const auto mi = as_index(prim["material"]);
        const json* m = mi ? element(root, "materials", *mi) : nullptr;
        if (!m) return;
        const std::size_t textures = collection_size(root, "textures");
        for (const auto& b : texture_bindings(*m, "/materials/" + std::to_string(*mi))) {
            if (!b.texture || *b.texture >= textures) continue;  // UNRESOLVED_REFERENCE, with the material
            const std::string attr = "TEXCOORD_" + std::to_string(b.set);
            if (!attrs.contains(attr)) {
                ctx.issues.add("MESH_PRIMITIVE_TOO_FEW_TEXCOORDS", child(pp, "material"),
                               "Material is incompatible with mesh primitive: Texture binding '" + b.pointer +
                                   "' needs '" + attr + "' attribute.");
            }
        }
    }

    void asset_version() {
        const json* asset = obj(root, "asset");
        if (!asset) return;
        // "major.minor" as a pair; (-1, -1) when it is not one.
        auto parse = [](const json& v) -> std::pair<long, long> {
            const std::pair<long, long> none{-1, -1};
            if (!v.is_string()) return none;
            const std::string s = v.get<std::string>();
            const auto dot = s.find('.');
            if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() || dot > 6 || s.size() - dot > 7)
                return none;
            for (std::size_t i = 0; i < s.size(); ++i) {
                if (i != dot && (s[i] < '0' || s[i] > '9')) return none;
            }
            return {std::stol(s.substr(0, dot)), std::stol(s.substr(dot + 1))};
        };
        const auto version = asset->contains("version") ? parse((*asset)["version"]) : std::pair<long, long>{-1, -1};
        if (version.first >= 0) {
            if (version.first != 2) {
                ctx.issues.add("UNKNOWN_ASSET_MAJOR_VERSION", "/asset/version",
                               "Unknown glTF major asset version: " + std::to_string(version.first) + ".");
            } else if (version.second > 0) {
                ctx.issues.add("UNKNOWN_ASSET_MINOR_VERSION", "/asset/version",
                               "Unknown glTF minor asset version: " + std::to_string(version.second) + ".");
            }
        }
        const auto min = asset->contains("minVersion") ? parse((*asset)["minVersion"]) : std::pair<long, long>{-1, -1};
        if (min.first >= 0 && version.first >= 0 && min > version) {
            ctx.issues.add("ASSET_MIN_VERSION_GREATER_THAN_VERSION", "/asset/minVersion",
                           "Asset minVersion '" + (*asset)["minVersion"].get<std::string>() +
                               "' is greater than version '" + (*asset)["version"].get<std::string>() + "'.");
        }
    }
};

void collect_bindings(const json& v, const std::string& p, std::vector<TextureBinding>& out, int depth) {
    // textureInfos sit at most a few objects deep (material / extensions / KHR_x / texture); the
    // bound keeps hostile nesting from exhausting the stack.
    if (!v.is_object() || depth > 6) return;
    for (auto it = v.begin(); it != v.end(); ++it) {
        const std::string cp = child(p, it.key());
        const json& c = it.value();
        if (!c.is_object()) continue;
        const std::string& k = it.key();
        const bool texture = k.size() > 7 && k.compare(k.size() - 7, 7, "Texture") == 0;
        if (texture && c.contains("index")) {
            std::size_t set = 0;
            if (const auto t = c.find("texCoord"); t != c.end() && as_index(*t)) set = *as_index(*t);
            const json* ext = object_at(c, "extensions");
            const json* tt = ext ? object_at(*ext, "KHR_texture_transform") : nullptr;
            if (tt && tt->contains("texCoord") && as_index((*tt)["texCoord"])) set = *as_index((*tt)["texCoord"]);
            out.push_back(TextureBinding{cp, &c, as_index(c["index"]), set});
        } else if (!texture) {
            collect_bindings(c, cp, out, depth + 1);  // pbrMetallicRoughness, extensions, KHR_materials_*
        }
    }
}

}  // namespace

std::vector<TextureBinding> texture_bindings(const json& material, const std::string& pointer) {
    std::vector<TextureBinding> out;
    collect_bindings(material, pointer, out, 0);
    return out;
}

void check_references(Context& ctx) {
    if (!ctx.root.is_object()) return;
    Refs r{ctx, ctx.root};
    bool quantized = false;
    if (const auto u = ctx.root.find("extensionsUsed"); u != ctx.root.end() && u->is_array()) {
        for (const auto& e : *u) quantized = quantized || e == "KHR_mesh_quantization";
    }
    r.simple();
    r.node_graph();
    r.node_transforms();
    r.primitives(quantized);
    r.asset_version();
}

}  // namespace verve::gl_asset_gen::validation
