#include "samples.h"

#include <bit>
#include <cmath>

#include "verve/formats/half.h"
#include "verve/formats/texture_codec.h"
#include "verve/formats/vmesh_geometry.h"
#include "verve/formats/vmesh_morph.h"

namespace verve::samples {

namespace {

using namespace vmesh;

// A unit quad (two triangles) in the z = 0 plane, translated by `x`.
void make_quad(Submesh& s, float x, bool tangents, bool uv1) {
    s.vertex_count = 4;
    s.attributes[static_cast<int>(Attribute::Position)] = {x, 0, 0, x + 1, 0, 0, x + 1, 1, 0, x, 1, 0};
    s.attributes[static_cast<int>(Attribute::Normal)] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    s.attributes[static_cast<int>(Attribute::Uv0)] = {0, 1, 1, 1, 1, 0, 0, 0};
    if (uv1) s.attributes[static_cast<int>(Attribute::Uv1)] = {0, 0, 1, 0, 1, 1, 0, 1};
    if (tangents) s.attributes[static_cast<int>(Attribute::Tangent)] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
    s.indices = {0, 1, 2, 0, 2, 3};
}

Texture make_texture(std::uint32_t w, std::uint32_t h, bool srgb, std::uint8_t seed) {
    Texture t;
    t.width = w;
    t.height = h;
    t.srgb = srgb;
    for (std::uint32_t l = 0;; ++l) {
        const std::uint32_t lw = std::max(1u, w >> l), lh = std::max(1u, h >> l);
        std::vector<std::uint8_t> level(std::size_t{lw} * lh * 4);
        for (std::size_t i = 0; i < level.size(); ++i) level[i] = static_cast<std::uint8_t>(seed + i * 7 + l);
        t.mips.push_back(std::move(level));
        if (lw == 1 && lh == 1) break;
    }
    return t;
}

}  // namespace

Mesh sample_mesh() {
    Mesh m;
    m.provenance = {"verve-tests", "0.1.0", 0x1234567890abcdefull};

    Material full;
    full.base_color_factor = {0.8f, 0.7f, 0.6f, 1.0f};
    full.emissive_factor = {1, 0.5f, 0};
    full.emissive_strength = 2;
    full.metallic_factor = 0.25f;
    full.roughness_factor = 0.5f;
    full.slots[static_cast<int>(TextureSlot::Occlusion)].texcoord = 1;
    full.slots[static_cast<int>(TextureSlot::Base)].matrix = {2, 0, 0, 2, 0.5f, 0.25f};
    Material plain;
    plain.alpha_mode = AlphaMode::Mask;
    plain.alpha_cutoff = 0.3f;
    plain.double_sided = true;
    m.materials = {full, plain};

    m.textures.push_back(make_texture(8, 4, true, 11));
    m.textures.push_back(make_texture(4, 4, false, 99));
    m.textures[1].sampler.wrap_s = 0x812F;

    Submesh pbr;
    pbr.node = 0;
    pbr.material = 0;
    make_quad(pbr, 0, true, true);
    pbr.textures = {0, 1, 1, 0, 1};
    Submesh base_only;
    base_only.node = 0;
    base_only.material = 1;
    make_quad(base_only, 2, false, false);
    base_only.index_type = IndexType::U16;
    base_only.textures = {0, kNoTexture, kNoTexture, kNoTexture, kNoTexture};
    Submesh morphed;
    morphed.node = 1;
    morphed.material = 1;
    make_quad(morphed, 4, false, false);
    morphed.attributes[static_cast<int>(Attribute::Color)] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
    morphed.morph_first_target = 0;
    morphed.morph_target_count = 2;
    morphed.morph_base_texel = 0;
    morphed.morph_texels_per_vertex = 2;
    m.submeshes = {pbr, base_only, morphed};

    m.morph.width = 8;
    m.morph.height = 2;
    m.morph.encoding = MorphEncoding::Rgba16f;
    m.morph.targets = {{"smile", 0.25f, 0.001f}, {"", 0.0f, 0.0005f}};
    for (std::uint32_t t = 0; t < m.morph.width * m.morph.height * 4; ++t) {
        const std::uint16_t h = fmt::float_to_half(0.125f * static_cast<float>(t % 5) - 0.25f);
        m.morph.texels.push_back(static_cast<std::uint8_t>(h & 0xff));
        m.morph.texels.push_back(static_cast<std::uint8_t>(h >> 8));
    }

    Node a;
    a.name = "Instanced";
    a.first_submesh = 0;
    a.submesh_count = 2;
    a.first_instance = 0;
    a.instance_count = 3;
    a.aabb_min = {0, 0, -1};
    a.aabb_max = {9, 1, 1};
    Node b;
    b.name = "Morphed \xc3\xa9";  // UTF-8
    b.first_submesh = 2;
    b.submesh_count = 1;
    b.aabb_min = {4, 0, 0};
    b.aabb_max = {5, 1, 0.5f};
    m.nodes = {a, b};
    for (int k = 0; k < 3; ++k) {
        Instance inst;
        inst.world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(k) * 3, 0, 0, 1};
        inst.source_node = 7;
        if (k == 2) {
            inst.world[0] = -1;  // mirrored
            inst.flags = kInstanceMirrored;
        }
        m.instances.push_back(inst);
    }
    for (Submesh& s : m.submeshes) s.variant_bits = derive_variant(m, s);
    return m;
}

venv::Environment sample_environment() {
    venv::Environment env;
    env.face_size = 8;
    env.fast = true;
    const std::uint32_t levels = 4;
    for (std::uint32_t i = 0; i < levels; ++i) {
        venv::Level level;
        level.size = env.face_size >> i;
        level.roughness = static_cast<float>(i) / static_cast<float>(levels - 1);
        level.samples = i == 0 ? 0 : 64u << i;
        const std::size_t n = venv::kFaceCount * level.size * level.size * 4;
        for (std::size_t k = 0; k < n; ++k)
            level.texels.push_back(fmt::float_to_half(k % 4 == 3 ? 1.0f : 0.5f + 0.01f * static_cast<float>(k % 17)));
        env.levels.push_back(std::move(level));
    }
    for (std::size_t i = 0; i < 9; ++i) env.sh[i] = {0.1f * float(i), 0.2f, -0.05f * float(i)};
    env.sh_window = 0.5f;
    env.source = {64, 32, 3, 1, 2, 1.5e4f, 1.25f, 0.0f};
    env.dfg.size = 4;
    for (std::size_t k = 0; k < 4 * 4 * 2; ++k) env.dfg.texels.push_back(fmt::float_to_half(0.05f * float(k)));
    return env;
}

ltc::Tables sample_ltc(ltc::Encoding encoding) {
    ltc::Tables t;
    t.size = 4;
    t.encoding = encoding;
    t.min_alpha = 1e-4f;
    t.max_theta_deg = 89.5f;
    for (std::uint32_t y = 0; y < t.size; ++y)
        for (std::uint32_t x = 0; x < t.size; ++x) {
            const float a = 0.1f + float(x), b = 0.01f * float(y);
            t.ltc1.push_back({a, b, -b, a + 0.5f});
            t.ltc2.push_back({0.9f - 0.1f * float(y), 0.05f * float(x), 0.3f, 0.0f});
            t.stats.push_back({0.01f * float(x + y), 0.02f, 0.001f, 0.0f});
        }
    return t;
}

vmesh::Mesh compact_sample_mesh(bool meshopt) {
    Mesh m = sample_mesh();
    QuantizeOptions options;
    options.color_bits = 16;
    QuantizeContext context;
    context.scene_diagonal = 4;
    context.uv_texels = {64, 64};
    for (Submesh& s : m.submeshes) {
        quantize_geometry(s, options, context);
        s.geometry.meshopt = meshopt;
    }
    return m;
}

void to_float_morph_atlas(Mesh& m) {
    std::vector<std::uint8_t> floats;
    for (std::size_t k = 0; k + 1 < m.morph.texels.size(); k += 2) {
        const float f =
            fmt::half_to_float(static_cast<std::uint16_t>(m.morph.texels[k] | (m.morph.texels[k + 1] << 8)));
        const auto bits = std::bit_cast<std::uint32_t>(f);
        for (int b = 0; b < 4; ++b) floats.push_back(static_cast<std::uint8_t>(bits >> (8 * b)));
    }
    m.morph.texels = std::move(floats);
    m.morph.encoding = MorphEncoding::Rgba32f;
}

Mesh coded_morph_sample_mesh() {
    Mesh m = compact_sample_mesh(true);
    to_float_morph_atlas(m);  // the exact floats the codes are quantized from
    quantize_morph_atlas(m, {1e-3, 1, 2, {}});
    return m;
}

Mesh encoded_texture_sample_mesh() {
    Mesh m = sample_mesh();
    for (std::size_t i = 0; i < m.textures.size(); ++i) {
        Texture& t = m.textures[i];
        const bool webp = i == 0;
        t.encoding = webp ? TextureEncoding::Webp : TextureEncoding::Png;
        t.level_count = static_cast<std::uint32_t>(t.mips.size());
        t.unit_vectors = !webp && !t.srgb;
        const std::size_t stored = webp ? 1 : t.mips.size();
        for (std::size_t l = 0; l < stored; ++l) {
            const std::uint32_t w = std::max(1u, t.width >> l), h = std::max(1u, t.height >> l);
            auto file = webp ? encode_webp(t.mips[l], w, h, {}) : encode_png(t.mips[l], w, h);
            t.stored.push_back(file ? std::move(*file) : std::vector<std::uint8_t>{});
        }
        t.mips.clear();  // write() stores the files; read() decodes and regenerates
    }
    return m;
}

Mesh shared_texture_sample_mesh() {
    Mesh m = encoded_texture_sample_mesh();
    Texture clamped = m.textures[0];
    clamped.sampler.wrap_s = clamped.sampler.wrap_t = 0x812F;  // CLAMP_TO_EDGE
    m.textures.push_back(clamped);
    Texture raw = sample_mesh().textures[0];
    m.textures.push_back(raw);
    raw.sampler.wrap_s = 0x8370;  // MIRRORED_REPEAT
    raw.sampler.mag_filter = 0x2600;
    m.textures.push_back(raw);
    m.submeshes[1].textures[static_cast<std::size_t>(TextureSlot::Base)] = 2;
    return m;
}

Mesh shared_geometry_sample_mesh() {
    Mesh m = compact_sample_mesh(true);
    Submesh moved = m.submeshes[1];
    moved.geometry.position_offset[0] += 8;
    auto& p = moved.attributes[static_cast<std::size_t>(Attribute::Position)];
    for (std::size_t i = 0; i < p.size(); i += 3) p[i] += 8;
    m.submeshes.insert(m.submeshes.begin() + 2, moved);
    m.nodes[0].submesh_count = 3;
    m.nodes[0].aabb_max[0] += 8;
    m.nodes[1].first_submesh = 3;
    return m;
}

}  // namespace verve::samples
