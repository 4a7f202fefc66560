// Skins (glTF 2.0 section 3.7.3) and the nodes that draw skinned meshes: the inverse-bind-matrices
// accessor's format and count, the joints' common root and the skeleton, and what a skinned node
// may set. Codes, severities and pointers as glTF-Validator reports them in its fixtures
// (corpus/validator/test/base/data/skin/, node/node_skin*.gltf).
#include <algorithm>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

bool all_equal(const json& a, std::initializer_list<double> values) {
    if (!a.is_array() || a.size() != values.size()) return false;
    std::size_t i = 0;
    for (double v : values) {
        if (!a[i].is_number() || a[i].get<double>() != v) return false;
        ++i;
    }
    return true;
}

// Node i and its ancestors (the parent links may loop: each node once).
std::vector<std::size_t> ancestors(std::size_t i, const std::vector<std::optional<std::size_t>>& parent) {
    std::vector<std::size_t> out;
    std::optional<std::size_t> cur = i;
    while (cur && out.size() <= parent.size()) {
        if (std::find(out.begin(), out.end(), *cur) != out.end()) break;
        out.push_back(*cur);
        cur = parent[*cur];
    }
    return out;
}

// The scenes each node is part of (its scene's roots and their descendants).
std::vector<std::vector<std::size_t>> scenes_of_nodes(const json& root) {
    const std::size_t n = collection_size(root, "nodes");
    std::vector<std::vector<std::size_t>> out(n);
    for_each_object(root, "scenes", [&](const json& scene, const std::string&, std::size_t s) {
        const json* roots = array_at(scene, "nodes");
        if (!roots) return;
        std::vector<std::size_t> stack;
        for (const auto& r : *roots) {
            if (const auto i = as_index(r); i && *i < n) stack.push_back(*i);
        }
        while (!stack.empty()) {
            const std::size_t i = stack.back();
            stack.pop_back();
            if (!out[i].empty() && out[i].back() == s) continue;  // seen in this scene (loops too)
            out[i].push_back(s);
            const json* node = element(root, "nodes", i);
            const json* children = node ? array_at(*node, "children") : nullptr;
            for (std::size_t k = 0; children && k < children->size(); ++k) {
                if (const auto c = as_index((*children)[k]); c && *c < n) stack.push_back(*c);
            }
        }
    });
    return out;
}

}  // namespace

std::vector<std::optional<std::size_t>> node_parents(const json& root) {
    const std::size_t n = collection_size(root, "nodes");
    std::vector<std::optional<std::size_t>> parent(n);
    for_each_object(root, "nodes", [&](const json& node, const std::string&, std::size_t i) {
        const json* children = array_at(node, "children");
        for (std::size_t k = 0; children && k < children->size(); ++k) {
            const auto c = as_index((*children)[k]);
            if (c && *c < n && !parent[*c]) parent[*c] = i;
        }
    });
    return parent;
}

bool has_transform(const json& node) {
    if (const auto m = node.find("matrix"); m != node.end()) {
        if (!all_equal(*m, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})) return true;
    }
    if (const auto t = node.find("translation"); t != node.end() && !all_equal(*t, {0, 0, 0})) return true;
    if (const auto r = node.find("rotation"); r != node.end() && !all_equal(*r, {0, 0, 0, 1})) return true;
    if (const auto s = node.find("scale"); s != node.end() && !all_equal(*s, {1, 1, 1})) return true;
    return false;
}

std::size_t joint_sets(const json& mesh) {
    std::size_t sets = 0;
    const json* prims = array_at(mesh, "primitives");
    for (std::size_t k = 0; prims && k < prims->size(); ++k) {
        const json* attrs = (*prims)[k].is_object() ? object_at((*prims)[k], "attributes") : nullptr;
        if (!attrs) continue;
        for (auto it = attrs->begin(); it != attrs->end(); ++it) sets += it.key().rfind("JOINTS_", 0) == 0;
    }
    return sets;
}

void check_skins(Context& ctx) {
    const json& root = ctx.root;
    const std::size_t n = collection_size(root, "nodes");
    const auto parent = node_parents(root);
    // Per skin: the nodes every joint descends from (or is); a skin without resolvable joints has none.
    std::vector<std::vector<std::size_t>> common_roots(collection_size(root, "skins"));
    for_each_object(root, "skins", [&](const json& skin, const std::string& p, std::size_t s) {
        const json* joints = array_at(skin, "joints");
        std::vector<std::size_t> resolved;
        for (std::size_t k = 0; joints && k < joints->size(); ++k) {
            const auto j = as_index((*joints)[k]);
            if (j && *j < n && std::find(resolved.begin(), resolved.end(), *j) == resolved.end()) resolved.push_back(*j);
        }
        auto& roots = common_roots[s];
        for (std::size_t k = 0; k < resolved.size(); ++k) {
            const auto up = ancestors(resolved[k], parent);
            if (k == 0) {
                roots = up;
            } else {
                roots.erase(std::remove_if(roots.begin(), roots.end(),
                                           [&](std::size_t r) { return std::find(up.begin(), up.end(), r) == up.end(); }),
                            roots.end());
            }
        }
        if (joints && !joints->empty() && roots.empty()) {
            ctx.issues.add("SKIN_NO_COMMON_ROOT", child(p, "joints"), "Joints do not have a common root.");
        }
        if (const auto sk = skin.find("skeleton"); sk != skin.end()) {
            const auto i = as_index(*sk);
            if (i && *i < n && std::find(roots.begin(), roots.end(), *i) == roots.end()) {
                ctx.issues.add("SKIN_SKELETON_INVALID", child(p, "skeleton"), "Skeleton node is not a common root.");
            }
        }
        const auto ibm = skin.find("inverseBindMatrices");
        const json* acc = ibm != skin.end() ? accessor_at(root, *ibm) : nullptr;
        if (!acc) return;
        const std::string ip = child(p, "inverseBindMatrices");
        if (get_or(*acc, "type", std::string()) != "MAT4" || get_or(*acc, "componentType", 0L) != 5126 ||
            get_or(*acc, "normalized", false)) {
            ctx.issues.add("SKIN_IBM_INVALID_FORMAT", ip,
                           "Invalid IBM accessor format '" + accessor_format(*acc) + "'. Must be one of ('{MAT4, FLOAT}').");
        }
        const auto count = get_or(*acc, "count", std::uint64_t{0});
        if (joints && acc->contains("count") && count < joints->size()) {
            ctx.issues.add("INVALID_IBM_ACCESSOR_COUNT", ip,
                           "IBM accessor must have at least " + std::to_string(joints->size()) + " elements. Found " +
                               std::to_string(count) + ".");
        }
    });
    // The nodes that draw a mesh with a skin, or a skinned mesh without one.
    std::optional<std::vector<std::vector<std::size_t>>> scenes;  // computed when first needed
    for_each_object(root, "nodes", [&](const json& node, const std::string& p, std::size_t i) {
        const auto mi = node.contains("mesh") ? as_index(node["mesh"]) : std::nullopt;
        const json* mesh = mi ? element(root, "meshes", *mi) : nullptr;
        const auto si = node.contains("skin") ? as_index(node["skin"]) : std::nullopt;
        const bool skinned = si && *si < common_roots.size();
        if (mesh && array_at(*mesh, "primitives")) {
            const std::size_t sets = joint_sets(*mesh);
            if (skinned && sets == 0) {
                ctx.issues.add("NODE_SKIN_WITH_NON_SKINNED_MESH", p, "Node has skin defined, but mesh has no joints data.");
            } else if (!node.contains("skin") && sets != 0) {
                ctx.issues.add("NODE_SKINNED_MESH_WITHOUT_SKIN", p, "Node uses skinned mesh, but has no skin defined.");
            }
        }
        if (!skinned) return;
        if (has_transform(node)) {
            ctx.issues.add("NODE_SKINNED_MESH_LOCAL_TRANSFORMS", p, "Local transforms will not affect a skinned mesh.");
        }
        if (parent[i]) {
            const auto up = ancestors(i, parent);
            const bool moved = std::any_of(up.begin() + 1, up.end(), [&](std::size_t a) {
                const json* an = element(root, "nodes", a);
                return an && has_transform(*an);
            });
            if (moved) {
                ctx.issues.add("NODE_SKINNED_MESH_PARENT_TRANSFORMS", p,
                               "Node with a skinned mesh has parent nodes with transforms. Parent transforms will not "
                               "affect a skinned mesh.");
            }
            ctx.issues.add("NODE_SKINNED_MESH_NON_ROOT", p,
                           "Node with a skinned mesh is not root. Parent transforms will not affect a skinned mesh.");
        }
        // Every scene that draws the node must hold the skeleton too (its top-most common root).
        const auto& roots = common_roots[*si];
        const auto top = std::find_if(roots.begin(), roots.end(), [&](std::size_t r) { return !parent[r]; });
        if (top == roots.end()) return;
        if (!scenes) scenes = scenes_of_nodes(root);
        const auto& mine = (*scenes)[i];
        const auto& theirs = (*scenes)[*top];
        const bool all = std::all_of(mine.begin(), mine.end(),
                                     [&](std::size_t s) { return std::find(theirs.begin(), theirs.end(), s) != theirs.end(); });
        if (!all) {
            ctx.issues.add("NODE_SKIN_NO_SCENE", p,
                           "A node with a skinned mesh is used in a scene that does not contain joint nodes.");
        }
    });
}

}  // namespace verve::gl_asset_gen::validation
