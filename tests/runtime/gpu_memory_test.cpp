// What the runtime holds in GPU memory (Renderer::gpu_bytes) and that the compact uploads draw
// the same: the coded morph atlas as 16-bit codes dequantised in the vertex shader against its
// decoded RGBA32F texels, the raw RGBA16F atlas against the same deltas as RGBA32F, and vmesh 1.2
// shared texture data and shared geometry uploaded once against each record uploaded on its own.
#include <catch2/catch.hpp>

#include <cstring>

#include "render_support.h"
#include "test_scenes.h"
#include "verve/formats/half.h"
#include "verve/formats/vmesh_morph.h"

using namespace verve;
using namespace verve::runtime;

namespace {

struct Drawn {
    std::vector<Image> frames;  // one per weight set
    GpuBytes bytes;
};

Drawn draw(vmesh::Mesh mesh, const std::vector<std::vector<float>>& weights = {{}}) {
    const Scene scene = test::scene_of(std::move(mesh));
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    Drawn d;
    d.bytes = (*r)->gpu_bytes();
    FrameOptions f = test::frame_at(30, -20, 4.5f, {0, 0.7f, 0}, 96);
    for (const std::vector<float>& w : weights) {
        f.morph_weights = w;
        auto img = (*r)->render(f);
        REQUIRE(img.ok());
        d.frames.push_back(std::move(*img));
    }
    return d;
}

void check_same(const Drawn& a, const Drawn& b) {
    REQUIRE(a.frames.size() == b.frames.size());
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
        INFO("frame " << i);
        CHECK(differing_pixels(a.frames[i], b.frames[i]) == 0);
    }
}

// morph_cube's RGBA16F atlas as the RGBA32F texels of the same deltas (half to float is exact).
vmesh::Mesh morph_cube_float() {
    vmesh::Mesh m = test::morph_cube();
    std::vector<std::uint8_t> texels(m.morph.texels.size() * 2);
    for (std::size_t c = 0; c < m.morph.texels.size() / 2; ++c) {
        std::uint16_t h = 0;
        std::memcpy(&h, &m.morph.texels[2 * c], 2);
        const float v = fmt::half_to_float(h);
        std::memcpy(&texels[4 * c], &v, 4);
    }
    m.morph.texels = std::move(texels);
    m.morph.encoding = vmesh::MorphEncoding::Rgba32f;
    return m;
}

const std::vector<std::vector<float>> kWeights = {{0.0f}, {0.5f}, {1.0f}, {-0.75f}};

}  // namespace

TEST_CASE("gpu memory: the coded morph atlas is uploaded as 16-bit codes and draws as its decode", "[gl][morph]") {
    vmesh::Mesh coded = morph_cube_float();
    vmesh::MorphBudget budget;
    budget.position = 1e-3;
    REQUIRE(vmesh::quantize_morph_atlas(coded, budget).has_value());
    REQUIRE(coded.morph.encoding == vmesh::MorphEncoding::Int16Meshopt);
    // The readers' decode (float32(code) * step, RGBA32F) uploaded as it is: the reference.
    vmesh::Mesh decoded = coded;
    decoded.morph.encoding = vmesh::MorphEncoding::Rgba32f;
    decoded.morph.steps.clear();
    decoded.morph.codes.clear();
    const Drawn a = draw(coded, kWeights), b = draw(decoded, kWeights);
    check_same(a, b);
    CHECK(differing_pixels(a.frames[0], a.frames[2]) > 200);  // the target moves the picture
    const std::size_t texels = std::size_t{coded.morph.width} * coded.morph.height;
    CHECK(a.bytes.morph_atlas == texels * 8);
    CHECK(b.bytes.morph_atlas == texels * 16);
    CHECK(a.bytes.total() + texels * 8 == b.bytes.total());
}

TEST_CASE("gpu memory: the raw RGBA16F and RGBA32F atlases draw the same deltas", "[gl][morph]") {
    const Drawn h = draw(test::morph_cube(), kWeights), f = draw(morph_cube_float(), kWeights);
    check_same(h, f);
    CHECK(h.bytes.morph_atlas == 64 * 8);
    CHECK(f.bytes.morph_atlas == 64 * 16);
}

TEST_CASE("gpu memory: shared texture data is uploaded once and sampled with each record's sampler", "[gl]") {
    // The base-only cube samples a copy of texture 0 that clamps and filters nearest, at uv * 3 - 1,
    // so that the wrap mode shows: a shared texture sampled with its owner's sampler would differ.
    vmesh::Mesh own = test::mixed_materials();
    vmesh::Texture copy = own.textures[0];
    copy.sampler.wrap_s = copy.sampler.wrap_t = 0x812F;  // GL_CLAMP_TO_EDGE
    copy.sampler.mag_filter = 0x2600;                    // GL_NEAREST
    own.textures.push_back(copy);
    own.submeshes[1].textures[0] = 4;
    own.materials[1].slots[0].matrix = {3, 0, 0, 3, -1, -1};
    vmesh::Mesh shared = own;
    shared.textures[4].shares_data_of = 0;
    // What the sharing record holds of its own is never uploaded.
    for (auto& level : shared.textures[4].mips) std::fill(level.begin(), level.end(), std::uint8_t{0});
    vmesh::Mesh owner_sampler = own;
    owner_sampler.textures[4].sampler = own.textures[0].sampler;

    const Drawn a = draw(own), b = draw(shared), c = draw(owner_sampler);
    check_same(a, b);
    CHECK(differing_pixels(a.frames[0], c.frames[0]) > 50);
    std::size_t level_bytes = 0;
    for (const auto& level : copy.mips) level_bytes += level.size();
    CHECK(a.bytes.textures == b.bytes.textures + level_bytes);
    CHECK(a.bytes.vertex == b.bytes.vertex);
}

TEST_CASE("gpu memory: shared geometry is uploaded once and drawn under each submesh's decode", "[gl]") {
    // Two base-only cubes at x -1.6 .. -0.4 and 0.4 .. 1.6 with different materials, their
    // positions Unorm16 codes of the unit box placed by each submesh's own position offset.
    vmesh::Mesh own = test::mixed_materials();
    vmesh::Submesh b = own.submeshes[1];
    vmesh::Submesh a = b;
    a.node = 0;
    a.material = 0;
    constexpr std::size_t kPos = 0;
    const std::vector<float> box = b.attributes[kPos];  // x 0.4 .. 1.6, y 0 .. 1.2, z -0.6 .. 0.6
    const std::array<float, 3> box_lo{0.4f, 0.0f, -0.6f};
    for (vmesh::Submesh* s : {&a, &b}) {
        const float x0 = s == &a ? -1.6f : 0.4f;
        s->geometry.formats[kPos] = vmesh::StreamFormat::Unorm16;
        s->geometry.position_offset = {x0, 0.0f, -0.6f};
        s->geometry.position_scale = 1.2f;
        std::vector<float>& p = s->attributes[kPos].edit();
        std::vector<std::uint8_t>& packed = s->geometry.packed[kPos].edit();
        packed.assign(std::size_t{s->vertex_count} * 8, 0);
        for (std::size_t v = 0; v < s->vertex_count; ++v)
            for (std::size_t k = 0; k < 3; ++k) {
                const float lo = s->geometry.position_offset[k];
                const float local = (box[3 * v + k] - box_lo[k]) / 1.2f;
                const auto q = static_cast<std::uint16_t>(local > 0.5f ? 65535 : 0);
                std::memcpy(&packed[8 * v + 2 * k], &q, 2);
                p[3 * v + k] = lo + 1.2f * static_cast<float>(q) / 65535.0f;
            }
    }
    a.variant_bits = b.variant_bits;
    own.submeshes = {a, b};
    vmesh::Mesh shared = own;
    shared.submeshes[1].geometry_source = 0;
    // What the sharing submesh holds of its own is never uploaded.
    std::fill(shared.submeshes[1].geometry.packed[kPos].begin(), shared.submeshes[1].geometry.packed[kPos].end(),
              std::uint8_t{0});
    std::fill(shared.submeshes[1].indices.begin(), shared.submeshes[1].indices.end(), 0u);

    const Drawn x = draw(own), y = draw(shared);
    check_same(x, y);
    std::size_t stream_bytes = 0;
    for (std::size_t k = 0; k < vmesh::kAttributeCount; ++k)
        if (!b.attributes[k].empty())
            stream_bytes += std::size_t{b.vertex_count} *
                            vmesh::stream_stride(static_cast<vmesh::Attribute>(k), b.geometry.formats[k]);
    CHECK(x.bytes.vertex == y.bytes.vertex + stream_bytes);
    CHECK(x.bytes.index == y.bytes.index + b.indices.size() * static_cast<std::size_t>(b.index_type));
}
