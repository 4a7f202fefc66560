#include "verve/runtime/draw_stream.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "verve/runtime/cull.h"

namespace verve::runtime {

const char* op_name(Op op) {
    switch (op) {
        case Op::SetPipeline: return "SET_PIPELINE";
        case Op::SetLights: return "SET_LIGHTS";
        case Op::BindIbl: return "BIND_IBL";
        case Op::DrawPbr: return "DRAW_PBR";
        case Op::DrawPbrInstanced: return "DRAW_PBR_INSTANCED";
    }
    return "?";
}

Stream build_stream(const StreamInput& input) {
    const vmesh::Mesh& mesh = *input.mesh;
    Stream stream;
    stream.lights = input.lights;
    stream.ibl_levels = input.ibl_levels;
    stream.features.area_light = has_area_light(input.lights);
    ShadowPlanInput plan;
    plan.mesh = &mesh;
    plan.lights = input.lights;
    plan.camera = input.camera;
    plan.aspect = input.aspect;
    plan.tile_size = input.shadow_tile_size;
    plan.max_cascades = input.max_cascades;
    plan.cull = input.cull;
    stream.shadows = plan_shadows(plan);
    stream.features.shadow = stream.shadows.depth_tiles > 0;
    stream.features.point_shadow = stream.shadows.point_casters > 0;
    stream.features.fog = input.fog;

    // Culling first, per node: nothing of a culled node reaches the stream.
    const std::vector<bool> visible =
        visible_nodes(mesh, frustum_from_matrix(input.view_projection), input.cull, stream.culled_nodes);

    // Group the visible submeshes by variant (std::map: increasing bits, submesh order inside).
    std::map<std::uint32_t, std::vector<std::uint32_t>> groups;
    for (std::uint32_t s = 0; s < mesh.submeshes.size(); ++s) {
        const vmesh::Submesh& sub = mesh.submeshes[s];
        if (sub.node < visible.size() && visible[sub.node]) groups[sub.variant_bits].push_back(s);
    }

    // Inside a group: opaque first (file order), blended last, farthest first.
    auto distance2 = [&](std::uint32_t s) {
        const vmesh::Node& n = mesh.nodes[mesh.submeshes[s].node];
        const Vec3 c{(n.aabb_min[0] + n.aabb_max[0]) / 2, (n.aabb_min[1] + n.aabb_max[1]) / 2,
                     (n.aabb_min[2] + n.aabb_max[2]) / 2};
        return dot(c - input.eye, c - input.eye);
    };
    auto blended = [&](std::uint32_t s) {
        return mesh.materials[mesh.submeshes[s].material].alpha_mode == vmesh::AlphaMode::Blend;
    };
    for (auto& [bits, submeshes] : groups)
        std::stable_sort(submeshes.begin(), submeshes.end(), [&](std::uint32_t a, std::uint32_t b) {
            if (blended(a) != blended(b)) return !blended(a);
            return blended(a) && distance2(a) > distance2(b);
        });

    for (const auto& [bits, submeshes] : groups) {
        Command pipeline;
        pipeline.op = Op::SetPipeline;
        pipeline.variant_bits = bits;
        pipeline.program = static_cast<std::uint32_t>(stream.programs.size());
        stream.programs.push_back(bits);
        stream.commands.push_back(pipeline);
        // The stream-order rule: lights and IBL are program state, so they follow every switch.
        stream.commands.push_back(Command{Op::SetLights, bits, pipeline.program});
        stream.commands.push_back(Command{Op::BindIbl, bits, pipeline.program});
        for (const std::uint32_t s : submeshes) {
            const vmesh::Submesh& sub = mesh.submeshes[s];
            const vmesh::Node& node = mesh.nodes[sub.node];
            Command draw;
            draw.variant_bits = bits;
            draw.program = pipeline.program;
            draw.node = sub.node;
            draw.submesh = s;
            draw.index_count = static_cast<std::uint32_t>(sub.indices.size());
            if (node.instance_count > 0) {
                draw.op = Op::DrawPbrInstanced;
                draw.first_instance = node.first_instance;
                draw.instance_count = node.instance_count;
            } else {
                draw.op = Op::DrawPbr;
            }
            stream.commands.push_back(draw);
        }
    }
    return stream;
}

namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string variant_text(std::uint32_t bits) {
    std::string out;
    for (const std::string& name : vmesh::variant_names(bits)) out += (out.empty() ? "" : "|") + name;
    return out.empty() ? "none" : out;
}

const char* light_kind_name(LightKind k) {
    switch (k) {
        case LightKind::Directional: return "directional";
        case LightKind::Point: return "point";
        case LightKind::Spot: return "spot";
        case LightKind::Rect: return "rect";
    }
    return "?";
}

}  // namespace

std::string dump(const Stream& stream, const vmesh::Mesh& mesh) {
    std::ostringstream out;
    static const char* const kFaces[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    for (const ShadowPass& p : stream.shadows.passes) {
        out << "SHADOW_PASS light=" << p.light << " kind=" << light_kind_name(p.kind);
        if (p.cascade >= 0) out << " cascade=" << p.cascade << "/" << p.cascade_count;
        if (p.face >= 0) out << " face=" << kFaces[p.face];
        out << " tile=" << p.tile << " culled=" << p.culled_nodes << " draws=" << p.draws << "\n";
    }
    for (const Command& c : stream.commands) {
        out << op_name(c.op);
        switch (c.op) {
            case Op::SetPipeline: out << " program=" << c.program << " variant=" << variant_text(c.variant_bits); break;
            case Op::SetLights: {
                out << " count=" << stream.lights.size() << " kinds=";
                std::string kinds;
                for (const Light& l : stream.lights)
                    kinds += (kinds.empty() ? "" : ",") + std::string(light_kind_name(l.kind));
                out << (kinds.empty() ? "none" : kinds) << " shadow=" << stream.shadows.casters()
                    << " area=" << (stream.features.area_light ? 1 : 0);
                break;
            }
            case Op::BindIbl: out << " levels=" << stream.ibl_levels; break;
            case Op::DrawPbr:
            case Op::DrawPbrInstanced:
                out << " node=" << c.node << " name=" << quoted(mesh.nodes[c.node].name) << " submesh=" << c.submesh
                    << " indices=" << c.index_count;
                if (c.op == Op::DrawPbrInstanced) out << " instances=" << c.instance_count;
                break;
        }
        out << "\n";
    }
    return out.str();
}

std::size_t count(const Stream& stream, Op op) {
    return static_cast<std::size_t>(
        std::count_if(stream.commands.begin(), stream.commands.end(), [op](const Command& c) { return c.op == op; }));
}

}  // namespace verve::runtime
