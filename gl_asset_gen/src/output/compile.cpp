// The pipeline (see compile.h): one function per step, the stages in their own files.
#include "verve/gl_asset_gen/output/compile.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/geometry/geometry_encode.h"
#include "verve/gl_asset_gen/geometry/submesh_merge.h"
#include "verve/gl_asset_gen/geometry/tangents.h"
#include "verve/gl_asset_gen/geometry/variants.h"
#include "verve/gl_asset_gen/output/report.h"
#include "verve/gl_asset_gen/scene/bake_transforms.h"
#include "verve/gl_asset_gen/scene/instancing.h"
#include "verve/gl_asset_gen/scene/morph.h"
#include "verve/gl_asset_gen/scene/skin.h"
#include "verve/gl_asset_gen/textures/materials.h"
#include "verve/gl_asset_gen/textures/spec_gloss.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace {

using vmesh::Attribute;
using vmesh::TextureSlot;

constexpr const char* kInternal = "InternalError";

// `work()` in a task arena of `jobs` threads (Options::jobs), or in the caller's arena when 0.
template <class Work>
auto in_arena(unsigned jobs, Work&& work) {
    if (jobs == 0) return work();
    tbb::task_arena arena(static_cast<int>(jobs));
    return arena.execute(std::forward<Work>(work));
}

fmt::Flush flush_of(const Options& options) {
    return options.fsync ? fmt::Flush::ToDisk : fmt::Flush::None;
}

// The accessors a primitive reads (mode, indices, attributes, morph targets) as a key: primitives
// of several meshes with equal keys draw the same data (submesh_merge.h, shared copies).
std::string primitive_source(const tinygltf::Primitive& prim) {
    std::string key = std::to_string(prim.mode) + ":" + std::to_string(prim.indices);
    for (const auto& [name, accessor] : prim.attributes) key += " " + name + "=" + std::to_string(accessor);
    for (const auto& target : prim.targets) {
        key += " |";
        for (const auto& [name, accessor] : target) key += " " + name + "=" + std::to_string(accessor);
    }
    return key;
}

// The float atlas --morph-precision names; at --geometry compressed a default (f16) atlas is
// coded instead (int16-meshopt within the position budget of the geometry, morph.h).
MorphAtlasOptions morph_atlas_options(const Options& o) {
    MorphAtlasOptions m;
    m.encoding =
        o.morph_precision == MorphPrecision::F32 ? vmesh::MorphEncoding::Rgba32f : vmesh::MorphEncoding::Rgba16f;
    m.max_width = o.morph_atlas_width;
    m.coded = o.geometry.level == GeometryLevel::Compressed && o.morph_precision == MorphPrecision::F16;
    m.position_budget = o.geometry.quantize.position_budget;
    return m;
}

struct Builder {
    Builder(const Document& d, const Options& o, diag::Reporter& r)
        : doc(d), options(o), reporter(r), textures(d, o), atlas(morph_atlas_options(o)) {}

    const Document& doc;
    const Options& options;
    diag::Reporter& reporter;
    Compiled out;
    TextureBaker textures;
    MorphAtlasBuilder atlas;
    std::map<int, MaterialPlan> plans;            // glTF material (-1: default) -> plan
    std::map<int, std::uint32_t> material_index;  // glTF material -> vmesh material
    bool failed = false;

    const MaterialPlan& plan(int material) {
        auto it = plans.find(material);
        if (it == plans.end()) it = plans.emplace(material, plan_material(doc, material, reporter)).first;
        return it->second;
    }

    std::uint32_t vmesh_material(int material) {
        const auto it = material_index.find(material);
        if (it != material_index.end()) return it->second;
        // glTF materials that compile to the same record share it (a scene needs one copy: 65
        // materials of ReciprocatingSaw are 10 distinct ones).
        const vmesh::Material& m = plan(material).material;
        const auto [same, added] = material_by_value.emplace(material_key(m), out.mesh.materials.size());
        if (added) out.mesh.materials.push_back(m);
        const auto index = static_cast<std::uint32_t>(same->second);
        material_index.emplace(material, index);
        return index;
    }

    // The bytes of every field of a material record, as a key: equal keys are equal records.
    static std::string material_key(const vmesh::Material& m) {
        std::string key;
        auto put = [&key](const auto& v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
        put(m.base_color_factor);
        put(m.emissive_factor);
        for (float f : {m.emissive_strength, m.metallic_factor, m.roughness_factor, m.normal_scale,
                        m.occlusion_strength, m.alpha_cutoff})
            put(f);
        put(m.alpha_mode);
        put(m.double_sided);
        for (const vmesh::TextureTransform& t : m.slots) {
            put(t.texcoord);
            put(t.matrix);
        }
        return key;
    }
    std::map<std::string, std::size_t> material_by_value;

    // A mesh primitive is read, given tangents, welded and ordered once, in local space (a
    // `Local`); each node placing it gets a baked copy (a `Placement`). Phase 1 gathers both in
    // order, phase 2 processes them in parallel, phase 3 assembles in order, so the output does
    // not depend on the thread count. Vertex-cache and fetch order do not depend on the transform;
    // the overdraw order is computed in local space. An instanced node's copy is not baked (its
    // vertices stay in the mesh's space; the instance matrices place them).
    struct Local {
        Geometry g;
        vmesh::Submesh s;      // material and texture slots
        int tangent_set = -1;  // generate tangents from uv0 (0) or uv1 (1); -1: none
        std::string pointer;
        std::string source;  // the primitive's accessors: equal for primitives that read the same data
        OptimizeStats stats;
        std::size_t last_use = 0;  // the last placed copy, which takes the geometry instead of copying it
    };
    struct Placed {
        std::size_t local = 0;
        const BakeTransform* xf = nullptr;  // null: instanced, not baked
        Geometry g;
        // g's bounds with every morph target at its extremes (morphed_bounds), found in phase 2
        std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    };
    struct PendingNode {
        vmesh::Node node;
        std::size_t first = 0;  // into placed
        std::size_t count = 0;
        std::vector<vmesh::Instance> instances;       // non-empty: drawn instanced
        std::vector<vmesh::MorphTarget> morph_table;  // the mesh's targets as this node weights them
    };
    std::vector<Local> locals;
    std::map<std::pair<int, int>, std::size_t> local_index;  // (mesh, primitive) -> locals
    std::vector<Placed> placed;
    std::vector<PendingNode> pending_nodes;
    std::vector<std::unique_ptr<BakeTransform>> transforms;

    // Phase 0: every primitive the plans place, read in parallel (reading is most of phase 1's
    // work). Phase 1 takes each where it would have read it, with its warnings and counts, so the
    // report is the same as a serial read's.
    struct ReadPrimitive {
        std::optional<Expected<std::optional<Geometry>>> geometry;
        diag::Reporter warnings;
        PrimitiveStats stats;
    };
    std::map<std::pair<int, int>, ReadPrimitive> read_ahead;

    void read_primitives(const std::vector<NodePlan>& node_plans) {
        std::vector<std::pair<int, int>> keys;
        for (const NodePlan& plan : node_plans) {
            const int mesh = doc.model.nodes[static_cast<std::size_t>(plan.node)].mesh;
            const auto count = doc.model.meshes[static_cast<std::size_t>(mesh)].primitives.size();
            for (std::size_t p = 0; p < count; ++p) {
                const auto key = std::make_pair(mesh, static_cast<int>(p));
                if (read_ahead.try_emplace(key).second) keys.push_back(key);
            }
        }
        tbb::parallel_for(std::size_t{0}, keys.size(), [&](std::size_t i) {
            ReadPrimitive& r = read_ahead.find(keys[i])->second;  // the map is not modified here
            r.geometry.emplace(read_primitive(doc, keys[i].first, keys[i].second, r.warnings, r.stats));
        });
    }

    // Phase 1 for one primitive: read, material, textures, which streams stay (once per primitive).
    void gather_primitive(int mesh, int p, const BakeTransform* xf) {
        const auto key = std::make_pair(mesh, p);
        auto found = local_index.find(key);
        if (found == local_index.end()) {
            ReadPrimitive& ahead = read_ahead.at(key);
            for (const auto& d : ahead.warnings.diagnostics()) reporter.add(d);
            out.stats.primitives += ahead.stats;
            auto read = std::move(*ahead.geometry);
            read_ahead.erase(key);
            if (!read) {
                reporter.add(read.error());
                failed = true;
                return;
            }
            if (!read->has_value()) {
                local_index.emplace(key, SIZE_MAX);  // skipped, with a warning already
                return;
            }
            Local item;
            item.g = std::move(**read);
            const auto& prim = doc.model.meshes[static_cast<std::size_t>(mesh)].primitives[static_cast<std::size_t>(p)];
            item.pointer = "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p);
            item.source = primitive_source(prim);
            const MaterialPlan& mp = plan(prim.material);
            if (mp.baked_transform) {
                auto& uv = mp.baked_texcoord == 0 ? item.g.uv0 : item.g.uv1;
                apply_uv_transform(uv, *mp.baked_transform);
                ++out.stats.uv_transforms_baked;
            }
            vmesh::Submesh& s = item.s;
            s.material = vmesh_material(prim.material);
            for (std::size_t slot = 0; slot < vmesh::kTextureSlotCount; ++slot) {
                if (mp.texture[slot] < 0) continue;
                s.textures[slot] =
                    textures.use(mp.texture[slot], role_of(static_cast<TextureSlot>(slot)), mp.pointer[slot]);
            }
            const StreamNeeds needs = stream_needs(s.textures, mp.material);
            if (needs.tangent) {
                if (item.g.tangent.empty()) {
                    item.tangent_set =
                        static_cast<int>(mp.material.slots[static_cast<std::size_t>(TextureSlot::Normal)].texcoord);
                    ++out.stats.tangents_generated;
                } else {
                    ++out.stats.tangents_kept;
                }
            }
            prune_streams(item.g, needs);
            prune_morph_streams(item.g);
            found = local_index.emplace(key, locals.size()).first;
            locals.push_back(std::move(item));
        }
        if (found->second == SIZE_MAX) return;
        Local& local = locals[found->second];
        out.stats.triangles_in += local.g.indices.size() / 3;
        local.last_use = placed.size();
        placed.push_back(Placed{found->second, xf, {}});
    }

    void process_all() {
        // Phase 2a: each primitive once, in local space.
        tbb::parallel_for(std::size_t{0}, locals.size(), [this](std::size_t i) {
            Local& l = locals[i];
            if (l.tangent_set >= 0) {
                generate_tangents(l.g, l.tangent_set == 0 ? l.g.uv0 : l.g.uv1);
                generated_tangent_deltas(l.g);
            }
            optimize(l.g, options.optimize, l.stats);
        });
        // Phase 2b: the placed copies (every copy before the moves that empty a Local), then baking.
        tbb::parallel_for(std::size_t{0}, placed.size(), [this](std::size_t i) {
            if (locals[placed[i].local].last_use != i) placed[i].g = locals[placed[i].local].g;
        });
        tbb::parallel_for(std::size_t{0}, placed.size(), [this](std::size_t i) {
            Placed& item = placed[i];
            if (locals[item.local].last_use == i) item.g = std::move(locals[item.local].g);
            if (item.xf) {
                bake_morph_targets(item.g, *item.xf);
                bake(item.g, *item.xf);
            }
            if (!item.g.indices.empty()) morphed_bounds(item.g, atlas.encoding(), item.lo, item.hi);
        });
    }

    // Phase 3: nodes and submeshes in order, with world AABBs; empty submeshes dropped. The
    // submeshes that draw alike merge (submesh_merge.h has the rules, plan_nodes the grouping).
    void assemble() {
        for (const Local& l : locals) {
            out.stats.optimize.vertices_merged += l.stats.vertices_merged;
            out.stats.optimize.degenerate_triangles_dropped += l.stats.degenerate_triangles_dropped;
        }
        std::vector<bool> warned(locals.size(), false);
        std::vector<std::size_t> parts, part_node;  // the placed items with triangles, in order
        std::vector<MergeKey> keys;
        std::vector<std::uint32_t> counts;
        std::vector<bool> apart;
        const auto placing = nodes_placing_each_source();
        for (std::size_t n = 0; n < pending_nodes.size(); ++n) {
            const PendingNode& pn = pending_nodes[n];
            const bool instanced = !pn.instances.empty();
            for (std::size_t i = pn.first; i < pn.first + pn.count; ++i) {
                const Placed& item = placed[i];
                if (item.g.indices.empty()) {
                    if (!warned[item.local]) {
                        reporter.warning("EmptyPrimitive", doc.file, locals[item.local].pointer,
                                         "the primitive has no triangle left and is skipped");
                    }
                    warned[item.local] = true;
                    continue;
                }
                const Local& l = locals[item.local];
                const bool blended = out.mesh.materials[l.s.material].alpha_mode == vmesh::AlphaMode::Blend;
                keys.push_back(merge_key(item.g, l.s.material, l.s.textures,
                                         MergeBlockers{blended, instanced, options.keep_submeshes}));
                counts.push_back(item.g.vertex_count);
                const auto placed_by = placing.find(l.source);  // absent for instanced nodes
                const bool copy = placed_by != placing.end() && placed_by->second > 1;
                const bool stays = item.g.vertex_count > (copy ? kSharedCopyVertices : kCrossNodeVertices);
                apart.push_back(instanced || options.keep_nodes || stays);
                parts.push_back(i);
                part_node.push_back(n);
            }
        }
        for (NodeGroups& planned : plan_merged_nodes(keys, counts, part_node, apart, pending_nodes.size())) {
            for (auto& group : planned.groups)
                for (std::size_t& k : group) k = parts[k];
            add_node(planned);
        }
        placed.clear();
        locals.clear();
    }

    // Per source (Local::source), how many nodes not drawn instanced place it.
    std::map<std::string, std::size_t> nodes_placing_each_source() const {
        std::map<std::string, std::size_t> count;
        for (const PendingNode& pn : pending_nodes) {
            if (!pn.instances.empty()) continue;
            std::set<std::string> sources;
            for (std::size_t i = pn.first; i < pn.first + pn.count; ++i) sources.insert(locals[placed[i].local].source);
            for (const std::string& source : sources) ++count[source];
        }
        return count;
    }

    // One node of plan_merged_nodes' plan: its submeshes (each group's parts appended to its first) and
    // its box, the union of its parts' (under every instance matrix when instanced).
    void add_node(const NodeGroups& planned) {
        PendingNode* pn = planned.source == kCombinedNode ? nullptr : &pending_nodes[planned.source];
        vmesh::Node node;
        if (pn) node = std::move(pn->node);
        const auto index = static_cast<std::uint32_t>(out.mesh.nodes.size());
        node.first_submesh = static_cast<std::uint32_t>(out.mesh.submeshes.size());
        const bool instanced = pn && !pn->instances.empty();
        std::optional<std::uint32_t> first_target;  // the node's target table, once it is used
        std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
        for (const auto& group : planned.groups) {
            for (std::size_t i : group) {
                for (std::size_t k = 0; k < 3; ++k) {
                    lo[k] = std::min(lo[k], placed[i].lo[k]);
                    hi[k] = std::max(hi[k], placed[i].hi[k]);
                }
            }
            Placed& item = placed[group.front()];
            Geometry& g = item.g;
            for (std::size_t k = 1; k < group.size(); ++k) {
                append_geometry(g, placed[group[k]].g);
                placed[group[k]].g = Geometry{};
            }
            out.stats.submeshes_merged += static_cast<std::uint32_t>(group.size() - 1);
            vmesh::Submesh s = locals[item.local].s;
            s.node = index;
            s.vertex_count = g.vertex_count;
            s.attributes[static_cast<std::size_t>(Attribute::Position)] = std::move(g.position);
            s.attributes[static_cast<std::size_t>(Attribute::Normal)] = std::move(g.normal);
            s.attributes[static_cast<std::size_t>(Attribute::Tangent)] = std::move(g.tangent);
            s.attributes[static_cast<std::size_t>(Attribute::Uv0)] = std::move(g.uv0);
            s.attributes[static_cast<std::size_t>(Attribute::Uv1)] = std::move(g.uv1);
            s.attributes[static_cast<std::size_t>(Attribute::Color)] = std::move(g.color);
            s.index_type = s.vertex_count <= 65535 ? vmesh::IndexType::U16 : vmesh::IndexType::U32;
            s.indices = std::move(g.indices);
            const bool morphed = !g.targets.empty();
            s.variant_bits = variant_bits(s.textures, instanced, morphed);
            out.stats.triangles_out += s.indices.size() / 3;
            out.stats.vertices_out += s.vertex_count;
            out.mesh.submeshes.push_back(std::move(s));
            if (morphed) {  // never merged, so never in the combined node
                if (!first_target) first_target = atlas.add_targets(pn->morph_table);
                atlas.add_submesh(out.mesh.submeshes.back(), out.mesh.submeshes.size() - 1, *first_target,
                                  std::move(g.targets));
            }
        }
        node.submesh_count = static_cast<std::uint32_t>(out.mesh.submeshes.size()) - node.first_submesh;
        if (instanced) {
            instance_bounds(pn->instances, lo, hi);
            node.first_instance = static_cast<std::uint32_t>(out.mesh.instances.size());
            node.instance_count = static_cast<std::uint32_t>(pn->instances.size());
            for (auto& inst : pn->instances) out.mesh.instances.push_back(inst);
        }
        node.aabb_min = lo;
        node.aabb_max = hi;
        out.mesh.nodes.push_back(std::move(node));
    }

    // The mesh's box [lo, hi] (model space) under every instance matrix: its 8 corners each.
    static void instance_bounds(const std::vector<vmesh::Instance>& instances, std::array<float, 3>& lo,
                                std::array<float, 3>& hi) {
        const std::array<float, 3> mlo = lo, mhi = hi;
        lo = {INFINITY, INFINITY, INFINITY};
        hi = {-INFINITY, -INFINITY, -INFINITY};
        for (const auto& inst : instances) {
            const auto& m = inst.world;
            for (int corner = 0; corner < 8; ++corner) {
                const double p[3] = {(corner & 1) ? mhi[0] : mlo[0], (corner & 2) ? mhi[1] : mlo[1],
                                     (corner & 4) ? mhi[2] : mlo[2]};
                for (std::size_t r = 0; r < 3; ++r) {
                    const auto w = static_cast<float>(m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
                    lo[r] = std::min(lo[r], w);
                    hi[r] = std::max(hi[r], w);
                }
            }
        }
    }

    void gather_node(const NodePlan& plan, std::map<int, std::uint32_t>& uses) {
        const auto& n = doc.model.nodes[static_cast<std::size_t>(plan.node)];
        const std::string ptr = "/nodes/" + std::to_string(plan.node);
        const bool instanced = !plan.instances.empty();
        const BakeTransform* xf = nullptr;
        if (!instanced) {
            transforms.push_back(std::make_unique<BakeTransform>(make_bake_transform(plan.world)));
            xf = transforms.back().get();
            if (xf->degenerate) {
                ++out.stats.degenerate_nodes;
                reporter.warning("DegenerateTransform", doc.file, ptr,
                                 "the node's world transform has a zero (or near-zero) scale; its geometry collapses");
            }
            if (xf->mirrored) ++out.stats.mirrored_nodes;
            if (uses[n.mesh]++ > 0) ++out.stats.flattened_copies;
        }
        auto table = morph_target_table(doc, plan.node, reporter);
        if (!table) {
            reporter.add(table.error());
            failed = true;
            return;
        }

        PendingNode pn;
        const auto& mesh = doc.model.meshes[static_cast<std::size_t>(n.mesh)];
        // A node standing for several glTF nodes is named after their mesh.
        const bool shared = plan.source_nodes > 1 && !mesh.name.empty();
        pn.node.name = n.name.empty() || shared ? mesh.name : n.name;
        pn.instances = plan.instances;
        pn.morph_table = std::move(*table);
        pn.first = placed.size();
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) gather_primitive(n.mesh, static_cast<int>(p), xf);
        pn.count = placed.size() - pn.first;
        if (pn.count > 0) pending_nodes.push_back(std::move(pn));
    }
};

}  // namespace

// The pipeline after the structural checks; `check_model` runs vmesh::validate at the end (run()
// leaves that to vmesh::write, which runs the same checks). `data_checks_passed` waits for the
// data checks running beside it; images are decoded only once they passed.
static std::optional<Compiled> compile_validated(const Document& input, const Options& options,
                                                 diag::Reporter& reporter, bool check_model,
                                                 const std::function<bool()>& data_checks_passed) {
    // Spec-gloss materials as metallic-roughness ones, on a copy made only when there is one
    // (spec_gloss.h); their textures are decoded, so only once the data checks passed.
    std::optional<Document> converted;
    if (has_spec_gloss(input)) {
        if (!data_checks_passed()) return std::nullopt;
        converted = convert_spec_gloss(input, reporter);
        if (!converted) return std::nullopt;
    }
    const Document& metal_rough = converted ? *converted : input;
    // Skinned meshes baked in the rest pose, on a copy made only when there is one (skin.h).
    std::optional<Document> skinned = bake_skins(metal_rough, options, reporter);
    if (reporter.has_errors()) return std::nullopt;
    if (skinned) converted.reset();
    const Document& doc = skinned ? *skinned : metal_rough;

    Builder b(doc, options, reporter);
    b.out.stats.source_bytes = doc.source_bytes;
    if (chosen_scene(doc.model) < 0 && !doc.model.nodes.empty()) {
        reporter.warning("NoScene", doc.file, "", "the asset has no scene; every root node is compiled");
    }
    auto plans = plan_nodes(doc, scene_placements(doc.model), options.flatten_instances, b.out.stats.instancing);
    if (!plans) {
        reporter.add(plans.error());
        return std::nullopt;
    }
    std::map<int, std::uint32_t> uses;
    b.read_primitives(*plans);
    for (const NodePlan& plan : *plans) {
        b.gather_node(plan, uses);
        if (b.failed) return std::nullopt;
    }
    b.process_all();
    b.assemble();
    if (auto e = b.atlas.finish(b.out.mesh, doc.file, reporter, b.out.stats.morph, scene_diagonal(b.out.mesh))) {
        reporter.add(*e);
        return std::nullopt;
    }
    if (!data_checks_passed()) return std::nullopt;
    if (!b.textures.bake(reporter)) return std::nullopt;
    b.out.mesh.textures = std::move(b.textures.textures());
    b.out.stats.textures = b.textures.stats();

    auto& mesh = b.out.mesh;
    b.out.stats.geometry = encode_geometry(mesh, options.geometry);
    mesh.provenance = {kGeneratorName, kGeneratorVersion, options_hash(options)};
    b.out.stats.nodes = static_cast<std::uint32_t>(mesh.nodes.size());
    b.out.stats.submeshes = static_cast<std::uint32_t>(mesh.submeshes.size());
    b.out.stats.materials = static_cast<std::uint32_t>(mesh.materials.size());
    for (const auto& s : mesh.submeshes) {
        if (s.variant_bits != vmesh::derive_variant(mesh, s)) {
            reporter.error(kInternal, doc.file, "", "variant bits disagree with vmesh::derive_variant");
            return std::nullopt;
        }
    }
    if (check_model) {
        if (auto ok = vmesh::validate(mesh); !ok) {
            reporter.error(kInternal, doc.file, "",
                           "the compiled model breaks a vmesh invariant: " + ok.error().message);
            return std::nullopt;
        }
    }
    return std::move(b.out);
}

// Validation, then the pipeline. The data checks (validate_model_data) read every accessor, and so
// does the compilation, which trusts none of them (primitives.cpp checks every index,
// accessors.cpp every sparse substitution, non-finite values are zeroed): so the two run side by
// side, and the report lists the checks' findings first, then the compilation's only when the
// checks found no error, exactly as if they had run one after the other.
static std::optional<Compiled> compile_impl(const Document& input, const Options& options, diag::Reporter& reporter,
                                            bool check_model) {
    validate_structure(input, reporter);
    if (reporter.has_errors()) {
        report_ignored_animations(input, options, reporter);
        return std::nullopt;
    }
    diag::Reporter data_findings;
    diag::Reporter compile_findings;
    tbb::task_group data_checks;
    data_checks.run([&] { validate_model_data(input, data_findings, options.strict); });
    bool waited = false;
    const auto data_checks_passed = [&] {
        if (!waited) data_checks.wait();
        waited = true;
        return !data_findings.has_errors();
    };
    std::optional<Compiled> compiled =
        compile_validated(input, options, compile_findings, check_model, data_checks_passed);
    data_checks_passed();
    for (const auto& d : data_findings.diagnostics()) reporter.add(d);
    report_ignored_animations(input, options, reporter);
    if (reporter.has_errors()) return std::nullopt;
    for (const auto& d : compile_findings.diagnostics()) reporter.add(d);
    return compiled;
}

std::optional<Compiled> compile(const Document& doc, const Options& options, diag::Reporter& reporter) {
    return in_arena(options.jobs, [&] { return compile_impl(doc, options, reporter, true); });
}

static RunResult run_impl(const std::filesystem::path& input, const std::filesystem::path& output,
                          const Options& options, const std::optional<std::filesystem::path>& report,
                          diag::Reporter& reporter) {
    RunResult result;
    auto finish = [&](diag::ExitCode exit) {
        result.exit = exit;
        if (report) {
            const std::string json =
                report_json(input.filename().string(), output.filename().string(), exit, result.stats, reporter);
            const std::vector<std::uint8_t> bytes(json.begin(), json.end());
            if (auto w = fmt::write_file_atomic(*report, bytes, flush_of(options)); !w) {
                reporter.error("IoError", report->string(), "", w.error().message);
                if (result.exit == diag::ExitCode::Ok) result.exit = diag::ExitCode::Io;
            }
        }
        return result;
    };
    LoadFailure failure;
    auto doc = load(input, options, reporter, failure);
    if (!doc) return finish(failure.exit);
    result.files_read = doc->files_read;
    auto compiled = compile_impl(*doc, options, reporter, false);
    if (!compiled) {
        for (const auto& d : reporter.diagnostics()) {
            if (d.code == kInternal) return finish(diag::ExitCode::Internal);
        }
        for (const auto& d : reporter.diagnostics()) {
            if (d.code == "IoError" && d.severity == diag::Severity::Error) return finish(diag::ExitCode::Io);
        }
        return finish(diag::ExitCode::InvalidInput);
    }
    result.stats = compiled->stats;
    doc.reset();  // the glTF's buffers are no longer needed: free them before the file is assembled
    auto bytes = vmesh::write(compiled->mesh);
    if (!bytes) {
        reporter.error(kInternal, output.string(), "",
                       "the compiled model breaks a vmesh invariant: " + bytes.error().message);
        return finish(diag::ExitCode::Internal);
    }
    compiled.reset();
    if (auto w = fmt::write_file_atomic(output, *bytes, flush_of(options)); !w) {
        reporter.error("IoError", output.string(), "", w.error().message);
        return finish(diag::ExitCode::Io);
    }
    result.stats.output_bytes = bytes->size();
    return finish(diag::ExitCode::Ok);
}

RunResult run(const std::filesystem::path& input, const std::filesystem::path& output, const Options& options,
              const std::optional<std::filesystem::path>& report, diag::Reporter& reporter) {
    return in_arena(options.jobs, [&] { return run_impl(input, output, options, report, reporter); });
}

}  // namespace verve::gl_asset_gen
