// Instancing (rules in instancing.h).
#include "verve/gl_asset_gen/scene/instancing.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "verve/gl_asset_gen/accessors.h"

namespace verve::gl_asset_gen {
namespace {

constexpr const char* kExtension = "EXT_mesh_gpu_instancing";

// T * R * S from one instance's values (the quaternion normalised in double; zero: identity).
Mat4 trs(const float* t, const float* r, const float* s) {
    tinygltf::Node n;
    if (t) n.translation = {t[0], t[1], t[2]};
    if (r) n.rotation = {r[0], r[1], r[2], r[3]};
    if (s) n.scale = {s[0], s[1], s[2]};
    return local_matrix(n);
}

// The effective default morph weights of a node (node.weights, else mesh.weights).
const std::vector<double>& weights_of(const Document& doc, const tinygltf::Node& n) {
    return n.weights.empty() ? doc.model.meshes[static_cast<std::size_t>(n.mesh)].weights : n.weights;
}

}  // namespace

vmesh::Instance make_instance(const Mat4& world, int source_node) {
    vmesh::Instance inst;
    for (std::size_t i = 0; i < 16; ++i) inst.world[i] = static_cast<float>(world[i]);
    const auto& m = inst.world;
    // The determinant of the stored floats, as vmesh::validate computes it, so the flag agrees.
    const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    inst.flags = det < 0 ? vmesh::kInstanceMirrored : 0u;
    inst.source_node = static_cast<std::uint32_t>(source_node);
    return inst;
}

Expected<std::optional<std::vector<Mat4>>> read_gpu_instances(const Document& doc, int node_index) {
    const auto& node = doc.model.nodes[static_cast<std::size_t>(node_index)];
    const auto ext = node.extensions.find(kExtension);
    if (ext == node.extensions.end()) return std::optional<std::vector<Mat4>>{};
    const std::string ptr = "/nodes/" + std::to_string(node_index) + "/extensions/" + kExtension + "/attributes";
    const tinygltf::Value& attributes = ext->second.Get("attributes");
    if (!attributes.IsObject() || attributes.Keys().empty())
        return diag::error("BadInstanceAttribute", doc.file, ptr, "names no instance attribute");
    struct Want {
        const char* name;
        std::uint32_t components;
        AccessorData data;
    };
    Want wants[] = {{"TRANSLATION", 3, {}}, {"ROTATION", 4, {}}, {"SCALE", 3, {}}};
    std::optional<std::uint32_t> count;
    for (const std::string& key : attributes.Keys()) {
        Want* want = nullptr;
        for (auto& w : wants)
            if (key == w.name) want = &w;
        const std::string here = ptr + "/" + diag::pointer_token(key);
        if (!want) {
            // Custom attributes (_ID, ...) are the application's: a renderer without them draws the same.
            if (!key.empty() && key[0] == '_') continue;
            return diag::error("BadInstanceAttribute", doc.file, here,
                               "is not an EXT_mesh_gpu_instancing attribute (TRANSLATION, ROTATION, SCALE)");
        }
        const tinygltf::Value& index = attributes.Get(key);
        if (!index.IsNumber()) return diag::error("BadInstanceAttribute", doc.file, here, "is not an accessor index");
        const int accessor = index.GetNumberAsInt();
        auto data = read_accessor(doc, accessor, here);
        if (!data) return data.error();
        const auto& a = doc.model.accessors[static_cast<std::size_t>(accessor)];
        const bool rotation = want->components == 4;
        const bool float_ok = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
        const bool norm_ok =
            rotation && a.normalized &&
            (a.componentType == TINYGLTF_COMPONENT_TYPE_BYTE || a.componentType == TINYGLTF_COMPONENT_TYPE_SHORT);
        if (data->components != want->components || (!float_ok && !norm_ok) ||
            a.type != (rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3)) {
            return diag::error("BadInstanceAttribute", doc.file, here,
                               "accessor " + std::to_string(accessor) + " must be " +
                                   (rotation ? "a VEC4 of floats or normalized bytes or shorts" : "a VEC3 of floats"));
        }
        for (float v : data->values) {
            if (!std::isfinite(v))
                return diag::error("NonFiniteTransform", doc.file, "/accessors/" + std::to_string(accessor),
                                   "holds NaN or infinity (an instance " + key + ")");
        }
        if (count && *count != data->count) {
            return diag::error("InstanceCountMismatch", doc.file, here,
                               "has " + std::to_string(data->count) + " elements, but another attribute has " +
                                   std::to_string(*count));
        }
        count = data->count;
        want->data = std::move(*data);
    }
    if (!count) return diag::error("BadInstanceAttribute", doc.file, ptr, "names no instance attribute");
    std::vector<Mat4> out;
    out.reserve(*count);
    for (std::size_t i = 0; i < *count; ++i) {
        auto at = [i](const Want& w) { return w.data.values.empty() ? nullptr : &w.data.values[i * w.components]; };
        out.push_back(trs(at(wants[0]), at(wants[1]), at(wants[2])));
    }
    return std::optional<std::vector<Mat4>>{std::move(out)};
}

Expected<std::vector<NodePlan>> plan_nodes(const Document& doc, const std::vector<Placement>& placements, bool flatten,
                                           InstancingStats& stats) {
    struct Use {
        const Placement* placement;
        std::optional<std::vector<Mat4>> gpu;  // EXT_mesh_gpu_instancing local matrices
    };
    std::vector<Use> uses;
    for (const Placement& pl : placements) {
        const auto& n = doc.model.nodes[static_cast<std::size_t>(pl.node)];
        if (n.mesh < 0) continue;
        auto gpu = read_gpu_instances(doc, pl.node);
        if (!gpu) return gpu.error();
        if (*gpu) ++stats.gpu_instancing_nodes;
        uses.push_back({&pl, std::move(*gpu)});
    }
    // Groups of uses that may share one instanced node: same mesh, same weights, no skin.
    std::map<std::pair<int, std::vector<double>>, std::vector<std::size_t>> groups;
    std::vector<const std::vector<std::size_t>*> group_of(uses.size(), nullptr);
    if (!flatten) {
        for (std::size_t u = 0; u < uses.size(); ++u) {
            const auto& n = doc.model.nodes[static_cast<std::size_t>(uses[u].placement->node)];
            if (n.skin >= 0) continue;  // posed per node by its skin, never shared
            groups[{n.mesh, weights_of(doc, n)}].push_back(u);
        }
        for (const auto& [key, members] : groups) {
            const bool any_gpu =
                std::any_of(members.begin(), members.end(), [&uses](std::size_t u) { return uses[u].gpu.has_value(); });
            if (any_gpu || members.size() >= kMinSharedUses)
                for (std::size_t u : members) group_of[u] = &members;
        }
    }
    std::vector<NodePlan> plans;
    for (std::size_t u = 0; u < uses.size(); ++u) {
        const Placement& pl = *uses[u].placement;
        if (const auto* members = group_of[u]) {
            if (members->front() != u) continue;  // folded into the group's first use
            NodePlan plan;
            plan.node = pl.node;
            plan.source_nodes = members->size();
            for (std::size_t m : *members) {
                const Placement& mp = *uses[m].placement;
                if (!uses[m].gpu) {
                    plan.instances.push_back(make_instance(mp.world, mp.node));
                    continue;
                }
                for (const Mat4& local : *uses[m].gpu)
                    plan.instances.push_back(make_instance(multiply(mp.world, local), mp.node));
            }
            ++stats.instanced_nodes;
            stats.instances += plan.instances.size();
            for (const auto& inst : plan.instances)
                if (inst.flags & vmesh::kInstanceMirrored) ++stats.mirrored_instances;
            plans.push_back(std::move(plan));
        } else if (uses[u].gpu) {  // flattened: one baked copy per instance
            for (const Mat4& local : *uses[u].gpu) plans.push_back({pl.node, multiply(pl.world, local), {}, 1});
        } else {
            plans.push_back({pl.node, pl.world, {}, 1});
        }
    }
    return plans;
}

}  // namespace verve::gl_asset_gen
