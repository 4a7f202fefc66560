// Shader variants: the leanest program per submesh, GLSL ES 3.00 only.
#include <catch2/catch.hpp>

#include <algorithm>

#include "test_scenes.h"
#include "verve/runtime/shader_variant.h"

using namespace verve;
using namespace verve::runtime;

namespace {
bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

TEST_CASE("the base-colour-only program samples no normal or emissive map", "[variant]") {
    const vmesh::Mesh mesh = test::mixed_materials();
    const std::uint32_t base_only = mesh.submeshes[1].variant_bits;
    REQUIRE(base_only == vmesh::kVariantPbr);
    const ShaderSource src = pbr_shader(base_only, SceneFeatures{true, false});
    CHECK_FALSE(has(src.defines, "HAS_NORMAL_MAP"));
    CHECK_FALSE(has(src.defines, "HAS_EMISSIVE"));
    // The preprocessed-away declarations: the defines are the only switch, so check both the
    // defines and that the sources are set up so that these samplers exist only under them.
    CHECK(src.fragment.find("#define HAS_NORMAL_MAP") == std::string::npos);
    CHECK(src.fragment.find("#define HAS_EMISSIVE") == std::string::npos);
    const auto normal_decl = src.fragment.find("uniform sampler2D u_normal_map;");
    const auto emissive_decl = src.fragment.find("uniform sampler2D u_emissive_map;");
    REQUIRE(normal_decl != std::string::npos);
    REQUIRE(emissive_decl != std::string::npos);
    CHECK(src.fragment.rfind("#ifdef HAS_NORMAL_MAP", normal_decl) != std::string::npos);
    CHECK(src.fragment.rfind("#ifdef HAS_EMISSIVE", emissive_decl) != std::string::npos);
    CHECK(src.vertex.find("#define HAS_NORMAL_MAP") == std::string::npos);

    const ShaderSource full = pbr_shader(mesh.submeshes[0].variant_bits, SceneFeatures{true, false});
    CHECK(has(full.defines, "HAS_NORMAL_MAP"));
    CHECK(has(full.defines, "HAS_EMISSIVE"));
    CHECK(has(full.defines, "HAS_SHADOW"));
    CHECK_FALSE(has(full.defines, "HAS_AREA_LIGHT"));
}

TEST_CASE("every program is GLSL ES 3.00 with the variant's defines", "[variant]") {
    for (std::uint32_t bits = 1; bits <= vmesh::kKnownVariantBits; bits += 2) {
        for (const ShaderSource& s : {pbr_shader(bits, {}), shadow_shader(bits), pick_shader(bits)}) {
            CHECK(s.vertex.rfind("#version 300 es\n", 0) == 0);
            CHECK(s.fragment.rfind("#version 300 es\n", 0) == 0);
            CHECK(s.fragment.find("#extension") == std::string::npos);
            CHECK(s.vertex.find("#extension") == std::string::npos);
        }
        const ShaderSource p = pbr_shader(bits, {});
        CHECK(has(p.defines, "HAS_INSTANCING") == ((bits & vmesh::kVariantInstanced) != 0));
        CHECK(has(p.defines, "HAS_MORPH") == ((bits & vmesh::kVariantMorph) != 0));
    }
}

TEST_CASE("LTC tables are declared only with an area light", "[variant]") {
    CHECK_FALSE(has(pbr_shader(1, {}).defines, "HAS_AREA_LIGHT"));
    CHECK(has(pbr_shader(1, SceneFeatures{false, true}).defines, "HAS_AREA_LIGHT"));
}
