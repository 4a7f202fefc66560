// .vmesh: round trip and the invariants the reader enforces.
#include <catch2/catch.hpp>

#include "samples.h"

using namespace verve;
using namespace verve::vmesh;

namespace {

std::vector<std::uint8_t> must_write(const Mesh& m) {
    auto bytes = write(m);
    INFO((bytes.ok() ? "" : bytes.error().message));
    REQUIRE(bytes.ok());
    return *bytes;
}

fmt::ErrorCode write_error(const Mesh& m) {
    auto bytes = write(m);
    REQUIRE_FALSE(bytes.ok());
    return bytes.error().code;
}

constexpr auto kTangent = static_cast<std::size_t>(Attribute::Tangent);
constexpr auto kNormalSlot = static_cast<std::size_t>(TextureSlot::Normal);

}  // namespace

TEST_CASE("vmesh: write -> read -> write is byte-identical", "[vmesh]") {
    const Mesh original = samples::sample_mesh();
    const auto first = must_write(original);
    auto back = read(first);
    INFO((back.ok() ? "" : back.error().message));
    REQUIRE(back.ok());
    CHECK(must_write(*back) == first);
    CHECK(must_write(original) == first);  // deterministic

    const Mesh& m = *back;
    REQUIRE(m.submeshes.size() == 3);
    CHECK(m.nodes[1].name == "Morphed \xc3\xa9");
    CHECK(m.submeshes[0].attributes == original.submeshes[0].attributes);
    CHECK(m.submeshes[1].indices == original.submeshes[1].indices);
    CHECK(m.submeshes[1].index_type == IndexType::U16);
    CHECK(m.textures[0].mips == original.textures[0].mips);
    CHECK(m.morph.texels == original.morph.texels);
    CHECK(m.morph.targets[0].name == "smile");
    CHECK(m.instances[2].flags == kInstanceMirrored);
    CHECK(m.provenance.options_hash == original.provenance.options_hash);
    CHECK(m.materials[0].slots[0].matrix == original.materials[0].slots[0].matrix);
}

TEST_CASE("vmesh: variant bits follow the texture slots, instances and morphs", "[vmesh]") {
    const Mesh m = samples::sample_mesh();
    CHECK(variant_names(m.submeshes[0].variant_bits) ==
          std::vector<std::string>{"pbr", "normal_map", "emissive", "instanced"});
    CHECK(variant_names(m.submeshes[1].variant_bits) == std::vector<std::string>{"pbr", "instanced"});
    CHECK(variant_names(m.submeshes[2].variant_bits) == std::vector<std::string>{"pbr", "morph"});
}

TEST_CASE("vmesh: a scene leaves out the chunks it does not need", "[vmesh]") {
    Mesh m = samples::sample_mesh();
    m.textures.clear();
    m.materials[0].slots[static_cast<int>(TextureSlot::Occlusion)].texcoord = 0;
    for (Submesh& s : m.submeshes) {
        s.textures.fill(kNoTexture);
        s.attributes[kTangent].clear();
        s.morph_target_count = s.morph_first_target = s.morph_base_texel = s.morph_texels_per_vertex = 0;
    }
    m.morph = {};
    m.instances.clear();
    m.nodes[0].instance_count = 0;
    for (Submesh& s : m.submeshes) s.variant_bits = derive_variant(m, s);
    const auto bytes = must_write(m);
    const std::string text(bytes.begin(), bytes.end());
    for (const char* tag : {"TEXR", "TEXD", "MRPH", "MRPD", "INST"}) CHECK(text.find(tag) == std::string::npos);
    auto back = read(bytes);
    REQUIRE(back.ok());
    CHECK(must_write(*back) == bytes);
}

TEST_CASE("vmesh: the writer refuses models the reader would reject", "[vmesh]") {
    Mesh m = samples::sample_mesh();
    SECTION("variant bits that do not match the slots") {
        m.submeshes[1].variant_bits |= kVariantEmissive;
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("a texture index past the texture table") {
        m.submeshes[0].textures[kNormalSlot] = 5;
        CHECK(write_error(m) == fmt::ErrorCode::BadReference);
    }
    SECTION("a negative texture index other than -1") {
        m.submeshes[0].textures[kNormalSlot] = -2;
        CHECK(write_error(m) == fmt::ErrorCode::BadReference);
    }
    SECTION("a normal map without tangents") {
        m.submeshes[0].attributes[kTangent].clear();
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("tangents without a normal map") {
        m.submeshes[1].attributes[kTangent] = m.submeshes[0].attributes[kTangent];
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("an index past the vertices") {
        m.submeshes[1].indices[4] = 4;
        CHECK(write_error(m) == fmt::ErrorCode::BadReference);
    }
    SECTION("NaN in a position") {
        m.submeshes[0].attributes[0][5] = std::numeric_limits<float>::quiet_NaN();
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("u16 indices with more than 65535 vertices") {
        Submesh& s = m.submeshes[1];
        s.vertex_count = 70000;
        for (auto& a : s.attributes)
            if (!a.empty()) a.resize(std::size_t{70000} * (a.size() / 4), 0.0f);
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("a slot sampling a UV set the submesh lacks") {
        m.materials[1].slots[0].texcoord = 1;
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("morph deltas past the atlas") {
        m.submeshes[2].morph_base_texel = 1;
        CHECK(write_error(m) == fmt::ErrorCode::BadReference);
    }
    SECTION("a mirrored flag that contradicts the matrix") {
        m.instances[0].flags = kInstanceMirrored;
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("a node range that names another node's submesh") {
        m.nodes[0].submesh_count = 3;
        CHECK(write_error(m) == fmt::ErrorCode::BadReference);
    }
    SECTION("an inverted bounding box") {
        m.nodes[1].aabb_min[0] = 10;
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
    SECTION("a mip chain of the wrong size") {
        m.textures[1].mips[1].pop_back();
        CHECK(write_error(m) == fmt::ErrorCode::BadValue);
    }
}

TEST_CASE("vmesh: an empty scene is a valid file", "[vmesh]") {
    Mesh m;
    m.provenance.generator = "verve-tests";
    const auto bytes = must_write(m);
    auto back = read(bytes);
    REQUIRE(back.ok());
    CHECK(back->nodes.empty());
}
