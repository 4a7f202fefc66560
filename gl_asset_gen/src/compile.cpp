// The pipeline (see compile.h): one function per step, the stages in their own files.
#include "verve/gl_asset_gen/compile.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>

#include <tbb/parallel_for.h>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/bake_transforms.h"
#include "verve/gl_asset_gen/materials.h"
#include "verve/gl_asset_gen/report.h"
#include "verve/gl_asset_gen/skin.h"
#include "verve/gl_asset_gen/tangents.h"
#include "verve/gl_asset_gen/validate.h"
#include "verve/gl_asset_gen/variants.h"

namespace verve::gl_asset_gen {
namespace {

using vmesh::Attribute;
using vmesh::TextureSlot;

constexpr const char* kInternal = "InternalError";

struct Builder {
    Builder(const Document& d, const Options& o, diag::Reporter& r)
        : doc(d), options(o), reporter(r), textures(d, o) {}

    const Document& doc;
    const Options& options;
    diag::Reporter& reporter;
    Compiled out;
    TextureBaker textures;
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
        const auto index = static_cast<std::uint32_t>(out.mesh.materials.size());
        out.mesh.materials.push_back(plan(material).material);
        material_index.emplace(material, index);
        return index;
    }

    // A mesh primitive is read, given tangents, welded and ordered once, in local space (a
    // `Local`); each node placing it gets a baked copy (a `Placement`). Phase 1 gathers both in
    // order, phase 2 processes them in parallel, phase 3 assembles in order, so the output does
    // not depend on the thread count. Vertex-cache and fetch order do not depend on the transform;
    // the overdraw order is computed in local space.
    struct Local {
        Geometry g;
        vmesh::Submesh s;      // material and texture slots
        int tangent_set = -1;  // generate tangents from uv0 (0) or uv1 (1); -1: none
        std::string pointer;
        OptimizeStats stats;
        std::size_t last_use = 0;  // the last placed copy, which takes the geometry instead of copying it
    };
    struct Placed {
        std::size_t local = 0;
        const BakeTransform* xf = nullptr;
        Geometry g;
    };
    struct PendingNode {
        vmesh::Node node;
        std::size_t first = 0;  // into placed
        std::size_t count = 0;
    };
    std::vector<Local> locals;
    std::map<std::pair<int, int>, std::size_t> local_index;  // (mesh, primitive) -> locals
    std::vector<Placed> placed;
    std::vector<PendingNode> pending_nodes;
    std::vector<std::unique_ptr<BakeTransform>> transforms;

    // Phase 1 for one primitive: read, material, textures, which streams stay (once per primitive).
    void gather_primitive(int mesh, int p, const BakeTransform& xf) {
        const auto key = std::make_pair(mesh, p);
        auto found = local_index.find(key);
        if (found == local_index.end()) {
            auto read = read_primitive(doc, mesh, p, reporter, out.stats.primitives);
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
            const auto& prim =
                doc.model.meshes[static_cast<std::size_t>(mesh)].primitives[static_cast<std::size_t>(p)];
            item.pointer = "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p);
            if (!prim.targets.empty()) {
                reporter.warning("MorphTargetsIgnored", doc.file, item.pointer + "/targets",
                                 "morph targets are not compiled yet (issue 4); the base shape is kept");
            }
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
                    item.tangent_set = static_cast<int>(
                        mp.material.slots[static_cast<std::size_t>(TextureSlot::Normal)].texcoord);
                    ++out.stats.tangents_generated;
                } else {
                    ++out.stats.tangents_kept;
                }
            }
            prune_streams(item.g, needs);
            found = local_index.emplace(key, locals.size()).first;
            locals.push_back(std::move(item));
        }
        if (found->second == SIZE_MAX) return;
        Local& local = locals[found->second];
        out.stats.triangles_in += local.g.indices.size() / 3;
        local.last_use = placed.size();
        placed.push_back(Placed{found->second, &xf, {}});
    }

    void process_all() {
        // Phase 2a: each primitive once, in local space.
        tbb::parallel_for(std::size_t{0}, locals.size(), [this](std::size_t i) {
            Local& l = locals[i];
            if (l.tangent_set >= 0) generate_tangents(l.g, l.tangent_set == 0 ? l.g.uv0 : l.g.uv1);
            optimize(l.g, options.optimize, l.stats);
        });
        // Phase 2b: the placed copies (every copy before the moves that empty a Local), then baking.
        tbb::parallel_for(std::size_t{0}, placed.size(), [this](std::size_t i) {
            if (locals[placed[i].local].last_use != i) placed[i].g = locals[placed[i].local].g;
        });
        tbb::parallel_for(std::size_t{0}, placed.size(), [this](std::size_t i) {
            if (locals[placed[i].local].last_use == i) placed[i].g = std::move(locals[placed[i].local].g);
            bake(placed[i].g, *placed[i].xf);
        });
    }

    // Phase 3: nodes and submeshes in order, with world AABBs; empty submeshes dropped.
    void assemble() {
        for (const Local& l : locals) {
            out.stats.optimize.vertices_merged += l.stats.vertices_merged;
            out.stats.optimize.degenerate_triangles_dropped += l.stats.degenerate_triangles_dropped;
        }
        std::vector<bool> warned(locals.size(), false);
        for (auto& pn : pending_nodes) {
            vmesh::Node node = std::move(pn.node);
            const auto index = static_cast<std::uint32_t>(out.mesh.nodes.size());
            node.first_submesh = static_cast<std::uint32_t>(out.mesh.submeshes.size());
            std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
            for (std::size_t i = pn.first; i < pn.first + pn.count; ++i) {
                Placed& item = placed[i];
                Geometry& g = item.g;
                if (g.indices.empty()) {
                    if (!warned[item.local]) {
                        reporter.warning("EmptyPrimitive", doc.file, locals[item.local].pointer,
                                         "the primitive has no triangle left and is skipped");
                    }
                    warned[item.local] = true;
                    continue;
                }
                for (std::size_t k = 0; k < g.position.size(); k += 3) {
                    for (std::size_t c = 0; c < 3; ++c) {
                        lo[c] = std::min(lo[c], g.position[k + c]);
                        hi[c] = std::max(hi[c], g.position[k + c]);
                    }
                }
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
                s.variant_bits = variant_bits(s.textures, false, false);
                out.stats.triangles_out += s.indices.size() / 3;
                out.stats.vertices_out += s.vertex_count;
                out.mesh.submeshes.push_back(std::move(s));
            }
            node.submesh_count = static_cast<std::uint32_t>(out.mesh.submeshes.size()) - node.first_submesh;
            if (node.submesh_count == 0) continue;
            node.aabb_min = lo;
            node.aabb_max = hi;
            out.mesh.nodes.push_back(std::move(node));
        }
        placed.clear();
        locals.clear();
    }

    void gather_node(const Placement& pl, std::map<int, std::uint32_t>& uses) {
        const auto& n = doc.model.nodes[static_cast<std::size_t>(pl.node)];
        if (n.mesh < 0) return;
        const std::string ptr = "/nodes/" + std::to_string(pl.node);
        transforms.push_back(std::make_unique<BakeTransform>(make_bake_transform(pl.world)));
        const BakeTransform& xf = *transforms.back();
        if (xf.degenerate) {
            ++out.stats.degenerate_nodes;
            reporter.warning(
                "DegenerateTransform", doc.file, ptr,
                "the node's world transform has a zero (or near-zero) scale; its geometry collapses");
        }
        if (xf.mirrored) ++out.stats.mirrored_nodes;
        if (uses[n.mesh]++ > 0) ++out.stats.flattened_copies;

        PendingNode pn;
        pn.node.name = n.name.empty() ? doc.model.meshes[static_cast<std::size_t>(n.mesh)].name : n.name;
        pn.first = placed.size();
        const auto& mesh = doc.model.meshes[static_cast<std::size_t>(n.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
            gather_primitive(n.mesh, static_cast<int>(p), xf);
        pn.count = placed.size() - pn.first;
        if (pn.count > 0) pending_nodes.push_back(std::move(pn));
    }
};

}  // namespace

std::uint64_t options_hash(const Options& o) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](std::uint64_t v) {
        for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 1099511628211ull;
    };
    mix(o.max_texture_size);
    mix(o.optimize ? 1 : 0);
    mix(o.flatten_instances ? 1 : 0);
    return h;
}

// The pipeline; `check_model` runs vmesh::validate at the end (run() leaves that to vmesh::write,
// which runs the same checks).
static std::optional<Compiled> compile_impl(const Document& input, const Options& options,
                                            diag::Reporter& reporter, bool check_model) {
    validate(input, reporter);
    report_ignored_animations(input, options, reporter);
    if (reporter.has_errors()) return std::nullopt;
    // Skinned meshes baked in the rest pose, on a copy made only when there is one (skin.h).
    const std::optional<Document> skinned = bake_skins(input, options, reporter);
    if (reporter.has_errors()) return std::nullopt;
    const Document& doc = skinned ? *skinned : input;

    Builder b(doc, options, reporter);
    b.out.stats.source_bytes = doc.source_bytes;
    if (chosen_scene(doc.model) < 0 && !doc.model.nodes.empty()) {
        reporter.warning("NoScene", doc.file, "", "the asset has no scene; every root node is compiled");
    }
    std::map<int, std::uint32_t> uses;
    for (const Placement& pl : scene_placements(doc.model)) b.gather_node(pl, uses);
    if (b.failed) return std::nullopt;
    b.process_all();
    b.assemble();
    if (b.out.stats.flattened_copies > 0 && !options.flatten_instances) {
        for (const auto& [mesh, count] : uses) {
            if (count < 2) continue;
            reporter.warning("InstancesFlattened", doc.file, "/meshes/" + std::to_string(mesh),
                             "the mesh is used by " + std::to_string(count) +
                                 " nodes and is baked into one copy per node (GPU instancing is issue 4; "
                                 "--flatten-instances silences this)");
        }
    }
    if (!b.textures.bake(reporter)) return std::nullopt;
    b.out.mesh.textures = std::move(b.textures.textures());
    b.out.stats.textures = b.textures.stats();

    auto& mesh = b.out.mesh;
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

std::optional<Compiled> compile(const Document& doc, const Options& options, diag::Reporter& reporter) {
    return compile_impl(doc, options, reporter, true);
}

RunResult run(const std::filesystem::path& input, const std::filesystem::path& output, const Options& options,
              const std::optional<std::filesystem::path>& report, diag::Reporter& reporter) {
    RunResult result;
    auto finish = [&](diag::ExitCode exit) {
        result.exit = exit;
        if (report) {
            const std::string json = report_json(input.filename().string(), output.filename().string(), exit,
                                                 result.stats, reporter);
            const std::vector<std::uint8_t> bytes(json.begin(), json.end());
            if (auto w = fmt::write_file_atomic(*report, bytes); !w) {
                reporter.error("IoError", report->string(), "", w.error().message);
                if (result.exit == diag::ExitCode::Ok) result.exit = diag::ExitCode::Io;
            }
        }
        return result;
    };
    LoadFailure failure;
    auto doc = load(input, reporter, failure);
    if (!doc) return finish(failure.exit);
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
    if (auto w = fmt::write_file_atomic(output, *bytes); !w) {
        reporter.error("IoError", output.string(), "", w.error().message);
        return finish(diag::ExitCode::Io);
    }
    result.stats.output_bytes = bytes->size();
    return finish(diag::ExitCode::Ok);
}

}  // namespace verve::gl_asset_gen
