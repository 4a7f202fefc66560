// The invariants of a .vmesh model (docs/formats/vmesh.md, "Invariants"), shared by the writer
// (so it never writes what the reader rejects) and the reader (after decoding).
#include <cmath>
#include <string>

#include "verve/formats/half.h"
#include "verve/formats/vmesh.h"
#include "vmesh_locate.h"
#include "vmesh_morph_data.h"
#include "vmesh_venc.h"

namespace verve::vmesh {

std::vector<std::string> variant_names(std::uint32_t bits) {
    static const char* kNames[] = {"pbr", "normal_map", "emissive", "instanced", "morph"};
    std::vector<std::string> out;
    for (std::uint32_t i = 0; i < 5; ++i)
        if (bits & (1u << i)) out.emplace_back(kNames[i]);
    return out;
}

std::string_view attribute_name(Attribute a) {
    static constexpr std::string_view kNames[] = {"position", "normal", "tangent", "uv0", "uv1", "color"};
    return kNames[static_cast<std::size_t>(a)];
}

std::string_view texture_slot_name(TextureSlot s) {
    static constexpr std::string_view kNames[] = {"base", "metallic_roughness", "normal", "emissive", "occlusion"};
    return kNames[static_cast<std::size_t>(s)];
}

std::string_view texture_encoding_name(TextureEncoding e) {
    switch (e) {
        case TextureEncoding::Rgba8: return "rgba8";
        case TextureEncoding::Png: return "png";
        case TextureEncoding::Webp: return "webp";
    }
    return "unknown";
}

std::string_view morph_encoding_name(MorphEncoding e) {
    switch (e) {
        case MorphEncoding::Rgba16f: return "rgba16f";
        case MorphEncoding::Rgba32f: return "rgba32f";
        case MorphEncoding::Int16Meshopt: return "int16-meshopt";
    }
    return "unknown";
}

std::uint32_t derive_variant(const Mesh& mesh, const Submesh& s) {
    std::uint32_t bits = kVariantPbr;
    if (s.textures[static_cast<std::size_t>(TextureSlot::Normal)] != kNoTexture) bits |= kVariantNormalMap;
    if (s.textures[static_cast<std::size_t>(TextureSlot::Emissive)] != kNoTexture) bits |= kVariantEmissive;
    if (s.node < mesh.nodes.size() && mesh.nodes[s.node].instance_count > 0) bits |= kVariantInstanced;
    if (s.morph_target_count > 0) bits |= kVariantMorph;
    return bits;
}

namespace {

using fmt::ErrorCode;

bool all_finite(std::span<const float> values) {
    for (float v : values)
        if (!std::isfinite(v)) return false;
    return true;
}

std::uint32_t max_mip_count(std::uint32_t w, std::uint32_t h) {
    std::uint32_t n = 1;
    for (std::uint32_t m = std::max(w, h); m > 1; m >>= 1) ++n;
    return n;
}

bool known_filter(std::uint32_t f, bool min) {
    if (f == 0x2600 || f == 0x2601) return true;  // NEAREST, LINEAR
    return min && f >= 0x2700 && f <= 0x2703;     // the four *_MIPMAP_* filters
}
bool known_wrap(std::uint32_t w) {
    return w == 0x2901 || w == 0x812F || w == 0x8370;
}  // REPEAT, CLAMP, MIRRORED

double det3(const std::array<float, 16>& m) {
    // Determinant of the upper-left 3x3 of a column-major 4x4.
    const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

}  // namespace

fmt::Result<void> validate(const Mesh& mesh, const Locator& at) {
    auto fail = [&](ErrorCode code, Table table, std::size_t index, const std::string& what) {
        return fmt::make_error(code, at(table, index), what);
    };
    const auto node_count = mesh.nodes.size();
    const auto submesh_count = mesh.submeshes.size();

    for (std::size_t n = 0; n < node_count; ++n) {
        const Node& node = mesh.nodes[n];
        const std::string who = "node " + std::to_string(n);
        if (std::uint64_t{node.first_submesh} + node.submesh_count > submesh_count)
            return fail(ErrorCode::BadReference, Table::Node, n, who + ": submesh range runs past the submesh table");
        if (std::uint64_t{node.first_instance} + node.instance_count > mesh.instances.size())
            return fail(ErrorCode::BadReference, Table::Node, n, who + ": instance range runs past the instance table");
        if (!all_finite(node.aabb_min) || !all_finite(node.aabb_max))
            return fail(ErrorCode::BadValue, Table::Node, n, who + ": bounding box is not finite");
        for (int k = 0; k < 3; ++k)
            if (node.aabb_min[k] > node.aabb_max[k])
                return fail(ErrorCode::BadValue, Table::Node, n, who + ": bounding box min exceeds max");
        for (std::uint32_t s = node.first_submesh; s < node.first_submesh + node.submesh_count; ++s)
            if (mesh.submeshes[s].node != n)
                return fail(ErrorCode::BadReference, Table::Submesh, s,
                            "submesh " + std::to_string(s) + " lies in the range of " + who + " but names node " +
                                std::to_string(mesh.submeshes[s].node));
    }

    for (std::size_t i = 0; i < submesh_count; ++i) {
        const Submesh& s = mesh.submeshes[i];
        const std::string who = "submesh " + std::to_string(i);
        auto bad = [&](ErrorCode code, const std::string& what) {
            return fail(code, Table::Submesh, i, who + ": " + what);
        };
        if (s.node >= node_count)
            return bad(ErrorCode::BadReference, "node " + std::to_string(s.node) + " does not exist");
        const Node& node = mesh.nodes[s.node];
        if (i < node.first_submesh || i >= std::size_t{node.first_submesh} + node.submesh_count)
            return bad(ErrorCode::BadReference, "is not in the submesh range of its node");
        if (s.material >= mesh.materials.size())
            return bad(ErrorCode::BadReference, "material " + std::to_string(s.material) + " does not exist");
        if (s.vertex_count == 0) return bad(ErrorCode::BadValue, "has no vertices");
        // A 1.2 sharing submesh read from a file holds its source's buffers (read() checked that
        // their counts agree): checked once, with the source, not again per sharing record (a small
        // file of many records would otherwise cost records x vertices).
        const Submesh* source = s.geometry_source >= 0 && static_cast<std::size_t>(s.geometry_source) < i
                                    ? &mesh.submeshes[static_cast<std::size_t>(s.geometry_source)]
                                    : nullptr;
        for (std::size_t a = 0; a < kAttributeCount; ++a) {
            const auto& stream = s.attributes[a];
            const std::string name(attribute_name(static_cast<Attribute>(a)));
            if (stream.empty() || (source && stream.shares_buffer_with(source->attributes[a]))) continue;
            if (stream.size() != std::uint64_t{s.vertex_count} * kAttributeComponents[a])
                return bad(ErrorCode::BadValue, name + " stream has " + std::to_string(stream.size()) +
                                                    " floats, expected " + std::to_string(s.vertex_count) + " x " +
                                                    std::to_string(kAttributeComponents[a]));
            if (!all_finite(stream)) return bad(ErrorCode::BadValue, name + " stream holds NaN or Inf");
        }
        if (s.attributes[static_cast<std::size_t>(Attribute::Position)].empty())
            return bad(ErrorCode::BadValue, "has no position stream");
        if (const std::string why = geometry_problem(s, source); !why.empty()) return bad(ErrorCode::BadValue, why);
        if ((s.variant_bits & ~kKnownVariantBits) != 0) return bad(ErrorCode::BadValue, "unknown variant bits set");
        const std::uint32_t want = derive_variant(mesh, s);
        if (s.variant_bits != want)
            return bad(ErrorCode::BadValue, "variant bits " + std::to_string(s.variant_bits) +
                                                " do not match its textures, instances and morphs (" +
                                                std::to_string(want) + ")");
        const bool has_tangent = !s.attributes[static_cast<std::size_t>(Attribute::Tangent)].empty();
        if (has_tangent != ((s.variant_bits & kVariantNormalMap) != 0))
            return bad(ErrorCode::BadValue, "a tangent stream is stored exactly when the submesh has a normal map");
        if (s.index_type != IndexType::U16 && s.index_type != IndexType::U32)
            return bad(ErrorCode::BadValue, "index type is neither u16 nor u32");
        // 65535 is the primitive-restart index WebGL2 always enables for u16 indices.
        if (s.index_type == IndexType::U16 && s.vertex_count > 65535)
            return bad(ErrorCode::BadValue, "u16 indices need at most 65535 vertices");
        if (s.indices.empty() || s.indices.size() % 3 != 0)
            return bad(ErrorCode::BadValue,
                       "index count " + std::to_string(s.indices.size()) + " is not a positive multiple of 3");
        const bool indices_checked = source && s.indices.shares_buffer_with(source->indices);
        for (std::size_t k = 0; !indices_checked && k < s.indices.size(); ++k)
            if (s.indices[k] >= s.vertex_count)
                return bad(ErrorCode::BadReference, "index " + std::to_string(k) + " is " +
                                                        std::to_string(s.indices[k]) + ", but the submesh has " +
                                                        std::to_string(s.vertex_count) + " vertices");
        for (std::size_t t = 0; t < kTextureSlotCount; ++t) {
            const std::int32_t tex = s.textures[t];
            const std::string slot(texture_slot_name(static_cast<TextureSlot>(t)));
            if (tex == kNoTexture) continue;
            if (tex < 0 || static_cast<std::size_t>(tex) >= mesh.textures.size())
                return bad(ErrorCode::BadReference, slot + " texture is " + std::to_string(tex) +
                                                        ", but the file has " + std::to_string(mesh.textures.size()) +
                                                        " textures");
            const std::uint32_t set = mesh.materials[s.material].slots[t].texcoord;
            const Attribute uv = set == 0 ? Attribute::Uv0 : Attribute::Uv1;
            if (s.attributes[static_cast<std::size_t>(uv)].empty())
                return bad(ErrorCode::BadValue,
                           slot + " texture samples uv" + std::to_string(set) + ", which the submesh does not store");
        }
        if (s.morph_target_count == 0) {
            if (s.morph_first_target != 0 || s.morph_base_texel != 0 || s.morph_texels_per_vertex != 0)
                return bad(ErrorCode::BadValue, "morph fields must be zero without morph targets");
        } else {
            if (std::uint64_t{s.morph_first_target} + s.morph_target_count > mesh.morph.targets.size())
                return bad(ErrorCode::BadReference, "morph targets run past the target table");
            if (s.morph_texels_per_vertex != 2 && s.morph_texels_per_vertex != 3)
                return bad(ErrorCode::BadValue, "morph texels per vertex must be 2 or 3");
            if (s.morph_texels_per_vertex == 3 && !has_tangent)
                return bad(ErrorCode::BadValue, "tangent morph deltas without a tangent stream");
            const std::uint64_t end = std::uint64_t{s.morph_base_texel} +
                                      std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
            if (end > std::uint64_t{mesh.morph.width} * mesh.morph.height)
                return bad(ErrorCode::BadReference, "morph deltas run past the atlas");
        }
    }

    for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
        const Material& mat = mesh.materials[m];
        auto bad = [&](const std::string& what) {
            return fail(ErrorCode::BadValue, Table::Material, m, "material " + std::to_string(m) + ": " + what);
        };
        const float scalars[] = {mat.emissive_strength, mat.metallic_factor,    mat.roughness_factor,
                                 mat.normal_scale,      mat.occlusion_strength, mat.alpha_cutoff};
        if (!all_finite(mat.base_color_factor) || !all_finite(mat.emissive_factor) || !all_finite(scalars))
            return bad("a factor is NaN or Inf");
        if (mat.alpha_mode != AlphaMode::Opaque && mat.alpha_mode != AlphaMode::Mask &&
            mat.alpha_mode != AlphaMode::Blend)
            return bad("unknown alpha mode");
        for (const TextureTransform& slot : mat.slots) {
            if (slot.texcoord > 1) return bad("texcoord set must be 0 or 1");
            if (!all_finite(slot.matrix)) return bad("texture transform is NaN or Inf");
        }
    }

    for (std::size_t t = 0; t < mesh.textures.size(); ++t) {
        const Texture& tex = mesh.textures[t];
        auto bad = [&](const std::string& what) {
            return fail(ErrorCode::BadValue, Table::Texture, t, "texture " + std::to_string(t) + ": " + what);
        };
        if (tex.width == 0 || tex.height == 0 || tex.width > kMaxTextureSize || tex.height > kMaxTextureSize)
            return bad("size " + std::to_string(tex.width) + "x" + std::to_string(tex.height) + " is outside 1.." +
                       std::to_string(kMaxTextureSize));
        const bool encoded = tex.encoding == TextureEncoding::Png || tex.encoding == TextureEncoding::Webp;
        if (tex.encoding != TextureEncoding::Rgba8 && !encoded) return bad("unknown encoding");
        if (tex.srgb && tex.unit_vectors) return bad("a normal map (unit vectors) cannot be sRGB");
        const std::size_t levels = tex.mip_count();
        if (levels == 0 || levels > max_mip_count(tex.width, tex.height))
            return bad(std::to_string(levels) + " mip levels for " + std::to_string(tex.width) + "x" +
                       std::to_string(tex.height));
        if (!encoded && (!tex.stored.empty() || tex.level_count != 0))
            return bad("rgba8 stores its texels in mips, not encoded files");
        if (encoded && (tex.stored.empty() || tex.stored.size() > levels))
            return bad(std::to_string(tex.stored.size()) + " stored files for " + std::to_string(levels) + " levels");
        if (encoded && tex.encoding == TextureEncoding::Webp && std::max(tex.width, tex.height) > 16383)
            return bad("WebP levels are at most 16383 texels wide");
        if (encoded && !tex.mips.empty() && tex.mips.size() != levels)
            return bad("decoded levels do not match the level count");
        for (std::size_t l = 0; l < tex.mips.size(); ++l) {
            const std::uint64_t w = std::max(1u, tex.width >> l), h = std::max(1u, tex.height >> l);
            if (tex.mips[l].size() != w * h * 4) return bad("mip " + std::to_string(l) + " has the wrong size");
        }
        if (!known_filter(tex.sampler.mag_filter, false) || !known_filter(tex.sampler.min_filter, true) ||
            !known_wrap(tex.sampler.wrap_s) || !known_wrap(tex.sampler.wrap_t))
            return bad("sampler holds an enum WebGL2 does not take");
    }

    const MorphAtlas& morph = mesh.morph;
    if (morph.targets.empty()) {
        if (morph.width != 0 || morph.height != 0 || !morph.texels.empty())
            return fail(ErrorCode::BadValue, Table::Morph, 0, "morph atlas without targets");
    } else {
        if (morph.width == 0 || morph.height == 0 || morph.width > kMaxTextureSize || morph.height > kMaxTextureSize)
            return fail(ErrorCode::BadValue, Table::Morph, 0,
                        "morph atlas size is outside 1.." + std::to_string(kMaxTextureSize));
        if (morph.encoding != MorphEncoding::Rgba16f && morph.encoding != MorphEncoding::Rgba32f &&
            morph.encoding != MorphEncoding::Int16Meshopt)
            return fail(ErrorCode::BadValue, Table::Morph, 0, "unknown morph encoding");
        if (const std::string why = morph_coding_problem(mesh); !why.empty())
            return fail(ErrorCode::BadValue, Table::MorphData, 0, "morph atlas (int16-meshopt): " + why);
        const std::size_t texel_bytes = morph.encoding == MorphEncoding::Rgba16f ? 8 : 16;
        if (morph.texels.size() != std::uint64_t{morph.width} * morph.height * texel_bytes)
            return fail(ErrorCode::BadValue, Table::Morph, 0, "morph atlas data has the wrong size");
        for (std::size_t k = 0; k < morph.texels.size(); k += texel_bytes / 4) {
            bool finite = true;
            if (texel_bytes == 8) {
                finite = fmt::half_is_finite(static_cast<std::uint16_t>(morph.texels[k] | (morph.texels[k + 1] << 8)));
            } else {
                const std::uint32_t bits = std::uint32_t{morph.texels[k]} | (std::uint32_t{morph.texels[k + 1]} << 8) |
                                           (std::uint32_t{morph.texels[k + 2]} << 16) |
                                           (std::uint32_t{morph.texels[k + 3]} << 24);
                finite = (bits & 0x7f800000u) != 0x7f800000u;
            }
            if (!finite) return fail(ErrorCode::BadValue, Table::MorphData, k, "morph atlas holds NaN or Inf");
        }
        for (std::size_t t = 0; t < morph.targets.size(); ++t)
            if (!std::isfinite(morph.targets[t].default_weight) || !std::isfinite(morph.targets[t].max_error))
                return fail(ErrorCode::BadValue, Table::MorphTarget, t,
                            "morph target " + std::to_string(t) + ": weight or error is NaN or Inf");
    }

    for (std::size_t k = 0; k < mesh.instances.size(); ++k) {
        const Instance& inst = mesh.instances[k];
        auto bad = [&](const std::string& what) {
            return fail(ErrorCode::BadValue, Table::Instance, k, "instance " + std::to_string(k) + ": " + what);
        };
        if (!all_finite(inst.world)) return bad("matrix holds NaN or Inf");
        if ((inst.flags & ~kInstanceMirrored) != 0) return bad("unknown flags set");
        if (((inst.flags & kInstanceMirrored) != 0) != (det3(inst.world) < 0))
            return bad("mirrored flag does not match the sign of the matrix determinant");
    }
    return {};
}

fmt::Result<void> validate(const Mesh& mesh) {
    return validate(mesh, [](Table, std::size_t) { return std::uint64_t{0}; });
}

}  // namespace verve::vmesh
