// The compact geometry stage (geometry_encode.h).
#include "verve/gl_asset_gen/geometry/geometry_encode.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

namespace verve::gl_asset_gen {

double scene_diagonal(const vmesh::Mesh& mesh) {
    std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (const vmesh::Node& n : mesh.nodes)
        for (std::size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], static_cast<double>(n.aabb_min[k]));
            hi[k] = std::max(hi[k], static_cast<double>(n.aabb_max[k]));
        }
    if (mesh.nodes.empty()) return 0;
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

namespace {

using vmesh::Attribute;

// Texels per uv unit of the finest texture sampling each uv set of `s`: the texture's larger edge
// times the largest scale of the slot's KHR_texture_transform (1 when baked or absent).
std::array<std::uint32_t, 2> uv_texels(const vmesh::Mesh& mesh, const vmesh::Submesh& s) {
    std::array<double, 2> texels{0, 0};
    const vmesh::Material& m = mesh.materials[s.material];
    for (std::size_t slot = 0; slot < vmesh::kTextureSlotCount; ++slot) {
        if (s.textures[slot] < 0) continue;
        const vmesh::Texture& t = mesh.textures[static_cast<std::size_t>(s.textures[slot])];
        const auto& x = m.slots[slot].matrix;
        const double scale = std::max({1e-30, double(std::hypot(x[0], x[1])), double(std::hypot(x[2], x[3]))});
        const std::uint32_t set = m.slots[slot].texcoord;
        texels[set] = std::max(texels[set], std::max(t.width, t.height) * scale);
    }
    return {static_cast<std::uint32_t>(std::min(std::ceil(texels[0]), 1e9)),
            static_cast<std::uint32_t>(std::min(std::ceil(texels[1]), 1e9))};
}

}  // namespace

const char* geometry_level_name(GeometryLevel level) {
    switch (level) {
        case GeometryLevel::Raw: return "raw";
        case GeometryLevel::Quantized: return "quantized";
        case GeometryLevel::Compressed: return "compressed";
    }
    return "unknown";
}

GeometryStats encode_geometry(vmesh::Mesh& mesh, const GeometryOptions& options) {
    GeometryStats stats;
    stats.level = geometry_level_name(options.level);
    stats.scene_diagonal = scene_diagonal(mesh);
    const std::size_t count = mesh.submeshes.size();
    std::vector<vmesh::GeometryErrors> errors(count);
    std::vector<std::array<std::uint32_t, 2>> texels(count);
    if (options.level != GeometryLevel::Raw) {
        std::vector<vmesh::QuantizeContext> contexts(count);
        for (std::size_t i = 0; i < count; ++i) {
            contexts[i].scene_diagonal = stats.scene_diagonal;
            contexts[i].uv_texels = texels[i] = uv_texels(mesh, mesh.submeshes[i]);
            mesh.submeshes[i].geometry.meshopt = options.level == GeometryLevel::Compressed;
        }
        // One task per stream (quantize_stream touches only its stream's fields), so that a scene
        // of one large submesh uses every core too.
        tbb::parallel_for(std::size_t{0}, count * vmesh::kAttributeCount, [&](std::size_t k) {
            const std::size_t i = k / vmesh::kAttributeCount, a = k % vmesh::kAttributeCount;
            errors[i][a] =
                vmesh::quantize_stream(mesh.submeshes[i], static_cast<Attribute>(a), options.quantize, contexts[i]);
        });
    }
    // Summaries in submesh order (the same numbers whatever the thread count).
    for (std::size_t i = 0; i < count; ++i) {
        const vmesh::Submesh& s = mesh.submeshes[i];
        for (std::size_t a = 0; a < vmesh::kAttributeCount; ++a) {
            if (s.attributes[a].empty()) continue;
            StreamSummary& sum = stats.attributes[a];
            const vmesh::StreamFormat f = s.geometry.formats[a];
            ++sum.streams;
            const std::uint64_t float_bytes = std::uint64_t{s.vertex_count} * vmesh::kAttributeComponents[a] * 4;
            stats.float_vertex_bytes += float_bytes;
            stats.gpu_vertex_bytes += std::uint64_t{s.vertex_count} * vmesh::stream_stride(Attribute(a), f);
            if (f == vmesh::StreamFormat::Float32) {
                ++sum.float_streams;
                continue;
            }
            const vmesh::StreamError& e = errors[i][a];
            sum.min_bits = sum.min_bits == 0 ? e.bits : std::min(sum.min_bits, e.bits);
            sum.max_bits = std::max(sum.max_bits, e.bits);
            sum.max_error = std::max(sum.max_error, e.max_error);
            double relative = 0;
            if (a == static_cast<std::size_t>(Attribute::Position) && stats.scene_diagonal > 0)
                relative = e.max_error / stats.scene_diagonal;
            if (a == static_cast<std::size_t>(Attribute::Uv0) || a == static_cast<std::size_t>(Attribute::Uv1))
                relative = e.max_error * texels[i][a - static_cast<std::size_t>(Attribute::Uv0)];
            sum.max_error_relative = std::max(sum.max_error_relative, relative);
        }
    }
    return stats;
}

nlohmann::ordered_json geometry_report_json(const GeometryStats& stats) {
    nlohmann::ordered_json j;
    j["level"] = stats.level;
    j["scene_diagonal"] = stats.scene_diagonal;
    j["float_vertex_bytes"] = stats.float_vertex_bytes;
    j["gpu_vertex_bytes"] = stats.gpu_vertex_bytes;
    nlohmann::ordered_json streams = nlohmann::ordered_json::object();
    for (std::size_t a = 0; a < vmesh::kAttributeCount; ++a) {
        const StreamSummary& s = stats.attributes[a];
        if (s.streams == 0) continue;
        nlohmann::ordered_json e;
        e["streams"] = s.streams;
        e["float32_streams"] = s.float_streams;
        const bool quantized = s.streams > s.float_streams;
        e["bits"] =
            quantized ? nlohmann::ordered_json::array({s.min_bits, s.max_bits}) : nlohmann::ordered_json(nullptr);
        const auto attribute = static_cast<Attribute>(a);
        switch (attribute) {
            case Attribute::Position:
                e["encoding"] = quantized ? "unorm16" : "float32";
                e["max_error"] = s.max_error;
                e["max_error_of_diagonal"] = s.max_error_relative;
                break;
            case Attribute::Normal:
            case Attribute::Tangent:
                e["encoding"] = quantized ? (s.max_bits > 8 ? "oct16" : "oct8") : "float32";
                e["max_error_degrees"] = s.max_error;
                break;
            case Attribute::Uv0:
            case Attribute::Uv1:
                e["encoding"] = quantized ? "unorm16" : "float32";
                e["max_error"] = s.max_error;
                e["max_error_texels"] = s.max_error_relative;
                break;
            case Attribute::Color:
                e["encoding"] = quantized ? (s.max_bits > 8 ? "unorm16" : "unorm8") : "float32";
                e["max_error"] = s.max_error;
                break;
            case Attribute::Count: break;
        }
        streams[std::string(vmesh::attribute_name(attribute))] = std::move(e);
    }
    j["streams"] = std::move(streams);
    return j;
}

}  // namespace verve::gl_asset_gen
