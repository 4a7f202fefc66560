// vinspect for .vmesh.
#include <sstream>

#include "json_parts.h"
#include "verve/formats/vmesh_geometry.h"

namespace verve::inspect {

namespace {

using namespace vmesh;

const char* alpha_mode_name(AlphaMode m) {
    switch (m) {
        case AlphaMode::Opaque: return "OPAQUE";
        case AlphaMode::Mask: return "MASK";
        case AlphaMode::Blend: return "BLEND";
    }
    return "UNKNOWN";
}

// A flat stream as a list of per-vertex tuples.
Json tuples(const std::vector<float>& stream, std::size_t components) {
    Json out = Json::array();
    for (std::size_t v = 0; v + components <= stream.size(); v += components) {
        Json t = Json::array();
        for (std::size_t k = 0; k < components; ++k) t.push_back(stream[v + k]);
        out.push_back(std::move(t));
    }
    return out;
}

// How the submesh's streams are stored (docs/formats/vmesh.md, "Compact geometry").
Json geometry_json(const Submesh& s) {
    const GeometryEncoding& g = s.geometry;
    Json streams = Json::object();
    for (std::size_t a = 0; a < kAttributeCount; ++a) {
        if (s.attributes[a].empty()) continue;
        const bool plain = g.formats[a] == StreamFormat::Float32;
        streams[std::string(attribute_name(static_cast<Attribute>(a)))] = {
            {"format", stream_format_name(g.formats[a])},
            {"bits", plain ? 32u : std::uint32_t{g.bits[a]}},
            {"stride", stream_stride(static_cast<Attribute>(a), g.formats[a])}};
    }
    return {{"meshopt", g.meshopt},
            {"streams", streams},
            {"position_offset", g.position_offset},
            {"position_scale", g.position_scale},
            {"uv_transform", g.uv_transform}};
}

// Bytes the runtime holds in GPU memory once the file is uploaded: vertex streams as stored
// (quantized ones stay quantized), indices, decoded texture levels, the morph atlas, instances.
Json gpu_bytes_json(const Mesh& mesh) {
    std::uint64_t vertex = 0, index = 0, texture = 0;
    for (const Submesh& s : mesh.submeshes) {
        for (std::size_t a = 0; a < kAttributeCount; ++a)
            if (!s.attributes[a].empty())
                vertex +=
                    std::uint64_t{s.vertex_count} * stream_stride(static_cast<Attribute>(a), s.geometry.formats[a]);
        index += s.indices.size() * static_cast<std::uint64_t>(s.index_type);
    }
    for (const Texture& t : mesh.textures)
        for (const auto& m : t.mips) texture += m.size();
    const std::uint64_t morph = mesh.morph.texels.size(), instances = mesh.instances.size() * kInstanceStride;
    return {{"vertex", vertex},     {"index", index},         {"textures", texture},
            {"morph_atlas", morph}, {"instances", instances}, {"total", vertex + index + texture + morph + instances}};
}

Json submesh_json(const Submesh& s, const Options& options) {
    Json j;
    j["node"] = s.node;
    j["material"] = s.material;
    j["variant"] = variant_names(s.variant_bits);
    j["variant_bits"] = s.variant_bits;
    j["vertex_count"] = s.vertex_count;
    j["index_count"] = s.indices.size();
    j["index_type"] = s.index_type == IndexType::U16 ? "u16" : "u32";
    Json attributes = Json::array();
    for (std::size_t a = 0; a < kAttributeCount; ++a)
        if (!s.attributes[a].empty()) attributes.push_back(attribute_name(static_cast<Attribute>(a)));
    j["attributes"] = attributes;
    j["geometry"] = geometry_json(s);
    j["geometry_source"] = s.geometry_source >= 0 ? Json(s.geometry_source) : Json(nullptr);
    Json textures;
    for (std::size_t t = 0; t < kTextureSlotCount; ++t)
        textures[std::string(texture_slot_name(static_cast<TextureSlot>(t)))] = s.textures[t];
    j["textures"] = textures;
    j["morph_targets"] = s.morph_target_count;
    if (s.morph_target_count > 0) {
        j["morph"] = {{"first_target", s.morph_first_target},
                      {"base_texel", s.morph_base_texel},
                      {"texels_per_vertex", s.morph_texels_per_vertex}};
    }
    if (options.data) {
        static const struct {
            Attribute attribute;
            const char* key;
        } kStreams[] = {{Attribute::Position, "positions"},
                        {Attribute::Normal, "normals"},
                        {Attribute::Tangent, "tangents"},
                        {Attribute::Uv0, "uv0"},
                        {Attribute::Uv1, "uv1"},
                        {Attribute::Color, "colors"}};
        for (const auto& stream : kStreams) {
            const auto a = static_cast<std::size_t>(stream.attribute);
            j[stream.key] = s.attributes[a].empty() ? Json(nullptr) : tuples(s.attributes[a], kAttributeComponents[a]);
        }
        j["indices"] = s.indices.get();
    }
    return j;
}

}  // namespace

Json vmesh_json(const Mesh& mesh, const Options& options) {
    Json j = format_head("vmesh", vmesh::kVersion.major, mesh.minor_version);
    j["provenance"] = {{"generator", mesh.provenance.generator},
                       {"generator_version", mesh.provenance.generator_version},
                       {"options_hash", mesh.provenance.options_hash}};
    Json nodes = Json::array();
    for (const Node& n : mesh.nodes) {
        Json submeshes = Json::array();
        for (std::uint32_t s = 0; s < n.submesh_count; ++s) submeshes.push_back(n.first_submesh + s);
        nodes.push_back({{"name", n.name},
                         {"aabb_min", n.aabb_min},
                         {"aabb_max", n.aabb_max},
                         {"submeshes", submeshes},
                         {"first_instance", n.first_instance},
                         {"instance_count", n.instance_count}});
    }
    j["nodes"] = nodes;
    Json submeshes = Json::array();
    for (const Submesh& s : mesh.submeshes) submeshes.push_back(submesh_json(s, options));
    j["submeshes"] = submeshes;
    j["gpu_bytes"] = gpu_bytes_json(mesh);
    Json textures = Json::array();
    for (const Texture& t : mesh.textures) {
        std::size_t bytes = 0, stored_bytes = 0;
        for (const auto& m : t.mips) bytes += m.size();  // decoded: what the GPU holds
        for (const auto& f : t.stored) stored_bytes += f.size();
        if (t.encoding == TextureEncoding::Rgba8) stored_bytes = bytes;
        textures.push_back({{"width", t.width},
                            {"height", t.height},
                            {"mips", t.mips.size()},
                            {"srgb", t.srgb},
                            {"unit_vectors", t.unit_vectors},
                            {"encoding", texture_encoding_name(t.encoding)},
                            {"stored_levels", t.encoding == TextureEncoding::Rgba8 ? t.mips.size() : t.stored.size()},
                            {"stored_bytes", stored_bytes},
                            {"shares_data_of", t.shares_data_of >= 0 ? Json(t.shares_data_of) : Json(nullptr)},
                            {"bytes", bytes},
                            {"sampler",
                             {{"mag_filter", t.sampler.mag_filter},
                              {"min_filter", t.sampler.min_filter},
                              {"wrap_s", t.sampler.wrap_s},
                              {"wrap_t", t.sampler.wrap_t}}}});
    }
    j["textures"] = textures;
    Json materials = Json::array();
    for (const Material& m : mesh.materials) {
        Json slots;
        for (std::size_t t = 0; t < kTextureSlotCount; ++t)
            slots[std::string(texture_slot_name(static_cast<TextureSlot>(t)))] = {{"texcoord", m.slots[t].texcoord},
                                                                                  {"transform", m.slots[t].matrix}};
        materials.push_back({{"base_color_factor", m.base_color_factor},
                             {"emissive_factor", m.emissive_factor},
                             {"emissive_strength", m.emissive_strength},
                             {"metallic_factor", m.metallic_factor},
                             {"roughness_factor", m.roughness_factor},
                             {"normal_scale", m.normal_scale},
                             {"occlusion_strength", m.occlusion_strength},
                             {"alpha_mode", alpha_mode_name(m.alpha_mode)},
                             {"alpha_cutoff", m.alpha_cutoff},
                             {"double_sided", m.double_sided},
                             {"slots", slots}});
    }
    j["materials"] = materials;
    if (mesh.morph.targets.empty()) {
        j["morph"] = nullptr;
    } else {
        Json targets = Json::array();
        for (std::size_t i = 0; i < mesh.morph.targets.size(); ++i) {
            const MorphTarget& t = mesh.morph.targets[i];
            targets.push_back({{"name", t.name}, {"default_weight", t.default_weight}, {"max_error", t.max_error}});
            // int16-meshopt: the target's position, normal and tangent steps (delta = code * step).
            if (i < mesh.morph.steps.size()) targets.back()["steps"] = mesh.morph.steps[i];
        }
        j["morph"] = {{"targets", mesh.morph.targets.size()},
                      {"atlas_width", mesh.morph.width},
                      {"atlas_height", mesh.morph.height},
                      {"encoding", morph_encoding_name(mesh.morph.encoding)},
                      {"target_list", targets}};
    }
    if (mesh.instances.empty()) {
        j["instances"] = nullptr;
    } else {
        Json inst = {{"count", mesh.instances.size()}, {"stride", kInstanceStride}};
        if (options.data) {
            Json list = Json::array();
            for (const Instance& k : mesh.instances)
                list.push_back({{"world", k.world}, {"source_node", k.source_node}, {"flags", k.flags}});
            inst["list"] = list;
        }
        j["instances"] = inst;
    }
    return j;
}

std::string vmesh_summary(const Mesh& mesh) {
    std::ostringstream out;
    std::size_t triangles = 0, vertices = 0, texture_bytes = 0;
    for (const Submesh& s : mesh.submeshes) {
        triangles += s.indices.size() / 3;
        vertices += s.vertex_count;
    }
    std::size_t texture_stored = 0;  // bytes in the file: the raw levels, or the PNG / WebP files
    for (const Texture& t : mesh.textures) {
        for (const auto& m : t.mips) texture_bytes += m.size();
        if (t.shares_data_of >= 0) continue;  // its data are an earlier texture's, counted there
        for (const auto& f : t.stored) texture_stored += f.size();
        if (t.encoding == TextureEncoding::Rgba8)
            for (const auto& m : t.mips) texture_stored += m.size();
    }
    out << "vmesh " << vmesh::kVersion.major << "." << mesh.minor_version << " by " << mesh.provenance.generator << " "
        << mesh.provenance.generator_version << "\n";
    out << "  " << mesh.nodes.size() << " nodes, " << mesh.submeshes.size() << " submeshes, " << vertices
        << " vertices, " << triangles << " triangles\n";
    out << "  " << mesh.materials.size() << " materials, " << mesh.textures.size() << " textures (" << texture_stored
        << " bytes stored, " << texture_bytes << " bytes decoded)\n";
    if (!mesh.morph.targets.empty())
        out << "  morph atlas " << mesh.morph.width << "x" << mesh.morph.height << " "
            << morph_encoding_name(mesh.morph.encoding) << ", " << mesh.morph.targets.size() << " targets\n";
    if (!mesh.instances.empty())
        out << "  " << mesh.instances.size() << " instances (stride " << kInstanceStride << ")\n";
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        out << "  submesh " << i << ": node '" << mesh.nodes[s.node].name << "', material " << s.material << ", "
            << s.vertex_count << " vertices, " << s.indices.size() / 3 << " triangles, variant";
        const char* sep = " ";
        for (const auto& name : variant_names(s.variant_bits)) {
            out << sep << name;
            sep = "|";
        }
        out << "\n";
    }
    return out.str();
}

}  // namespace verve::inspect
