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

// Walks up the parent links: each walk lists a node and its ancestors, each once even where the
// links loop (NODE_LOOP), in time linear in what it lists (a hostile file can hold long chains
// and many joints).
class Ancestors {
  public:
    explicit Ancestors(const std::vector<std::optional<std::size_t>>& parent)
        : parent_(parent), walk_of_(parent.size(), SIZE_MAX) {}

    const std::vector<std::size_t>& of(std::size_t i) {
        ++walk_;
        out_.clear();
        for (std::optional<std::size_t> cur = i; cur && walk_of_[*cur] != walk_; cur = parent_[*cur]) {
            walk_of_[*cur] = walk_;
            out_.push_back(*cur);
        }
        return out_;
    }

  private:
    const std::vector<std::optional<std::size_t>>& parent_;
    std::vector<std::size_t> walk_of_;  // the last walk that listed each node
    std::size_t walk_ = 0;
    std::vector<std::size_t> out_;
};

// The scenes that draw node i: those that list it or one of its ancestors. `listed[n]`: the
// scenes whose `nodes` name node n.
std::vector<std::size_t> scenes_drawing(std::size_t i, Ancestors& up,
                                        const std::vector<std::vector<std::size_t>>& listed) {
    std::vector<std::size_t> out;
    for (std::size_t a : up.of(i)) out.insert(out.end(), listed[a].begin(), listed[a].end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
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
    Ancestors up(parent);
    // Per skin: the nodes every joint descends from (or is), nearest first; a skin without
    // resolvable joints has none.
    std::vector<std::vector<std::size_t>> common_roots(collection_size(root, "skins"));
    // The common roots are the first joint's chain of ancestors from the joints' lowest common
    // ancestor up. Each other joint walks up only until it meets that chain or a node an earlier
    // walk passed (whose meeting point is remembered): every node is walked once per skin.
    constexpr std::size_t kNone = SIZE_MAX, kUnset = SIZE_MAX - 1;
    std::vector<std::size_t> chain_pos(n, kNone), meets(n, kUnset);
    std::vector<std::size_t> walk_of(n, SIZE_MAX);
    std::size_t walks = 0;
    for_each_object(root, "skins", [&](const json& skin, const std::string& p, std::size_t s) {
        const json* joints = array_at(skin, "joints");
        std::vector<std::size_t> resolved;
        for (std::size_t k = 0; joints && k < joints->size(); ++k) {
            const auto j = as_index((*joints)[k]);
            if (j && *j < n) resolved.push_back(*j);
        }
        auto& roots = common_roots[s];
        if (!resolved.empty()) {
            const std::vector<std::size_t> chain = up.of(resolved[0]);  // nearest first
            for (std::size_t k = 0; k < chain.size(); ++k) chain_pos[chain[k]] = k;
            std::vector<std::size_t> touched, path;
            std::size_t lowest = 0;  // the chain position of the lowest common ancestor so far
            for (std::size_t j : resolved) {
                ++walks;
                path.clear();
                std::size_t met = kNone;
                for (std::optional<std::size_t> cur = j; cur; cur = parent[*cur]) {
                    if (chain_pos[*cur] != kNone) {
                        met = chain_pos[*cur];
                        break;
                    }
                    if (meets[*cur] != kUnset) {
                        met = meets[*cur];
                        break;
                    }
                    if (walk_of[*cur] == walks) break;  // a loop off the chain
                    walk_of[*cur] = walks;
                    path.push_back(*cur);
                }
                for (std::size_t node : path) meets[node] = met, touched.push_back(node);
                if (met == kNone) {
                    lowest = kNone;
                    break;
                }
                lowest = std::max(lowest, met);
            }
            if (lowest != kNone) roots.assign(chain.begin() + static_cast<std::ptrdiff_t>(lowest), chain.end());
            for (std::size_t node : chain) chain_pos[node] = kNone;
            for (std::size_t node : touched) meets[node] = kUnset;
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
            ctx.issues.add(
                "SKIN_IBM_INVALID_FORMAT", ip,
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
    std::vector<std::size_t> sets_of_mesh(collection_size(root, "meshes"), 0);  // joint_sets per mesh
    bool any_sets = false;
    for_each_object(root, "meshes", [&](const json& mesh, const std::string&, std::size_t m) {
        sets_of_mesh[m] = joint_sets(mesh);
        any_sets = any_sets || sets_of_mesh[m] != 0;
    });
    if (common_roots.empty() && !any_sets) return;    // no skin, no skinned mesh
    std::vector<std::vector<std::size_t>> listed(n);  // node -> the scenes whose nodes name it
    for_each_object(root, "scenes", [&](const json& scene, const std::string&, std::size_t s) {
        if (const json* roots = array_at(scene, "nodes")) {
            for (const auto& r : *roots) {
                if (const auto i = as_index(r); i && *i < n) listed[*i].push_back(s);
            }
        }
    });
    for_each_object(root, "nodes", [&](const json& node, const std::string& p, std::size_t i) {
        // SIZE_MAX: no index (element() finds nothing there).
        const std::size_t mi = node.contains("mesh") ? as_index(node["mesh"]).value_or(SIZE_MAX) : SIZE_MAX;
        const json* mesh = element(root, "meshes", mi);
        const std::size_t si = node.contains("skin") ? as_index(node["skin"]).value_or(SIZE_MAX) : SIZE_MAX;
        const bool skinned = si < common_roots.size();
        if (mesh && array_at(*mesh, "primitives")) {
            const std::size_t sets = sets_of_mesh[mi];
            if (skinned && sets == 0) {
                ctx.issues.add("NODE_SKIN_WITH_NON_SKINNED_MESH", p,
                               "Node has skin defined, but mesh has no joints data.");
            } else if (!node.contains("skin") && sets != 0) {
                ctx.issues.add("NODE_SKINNED_MESH_WITHOUT_SKIN", p, "Node uses skinned mesh, but has no skin defined.");
            }
        }
        if (!skinned) return;
        if (has_transform(node)) {
            ctx.issues.add("NODE_SKINNED_MESH_LOCAL_TRANSFORMS", p, "Local transforms will not affect a skinned mesh.");
        }
        if (parent[i]) {
            const auto& chain = up.of(i);
            const bool moved = std::any_of(chain.begin() + 1, chain.end(), [&](std::size_t a) {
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
        const auto& roots = common_roots[si];
        const auto top = std::find_if(roots.begin(), roots.end(), [&](std::size_t r) { return !parent[r]; });
        if (top == roots.end()) return;
        const auto mine = scenes_drawing(i, up, listed);
        const auto theirs = scenes_drawing(*top, up, listed);
        const bool all = std::all_of(mine.begin(), mine.end(), [&](std::size_t s) {
            return std::find(theirs.begin(), theirs.end(), s) != theirs.end();
        });
        if (!all) {
            ctx.issues.add("NODE_SKIN_NO_SCENE", p,
                           "A node with a skinned mesh is used in a scene that does not contain joint nodes.");
        }
    });
}

}  // namespace verve::gl_asset_gen::validation
