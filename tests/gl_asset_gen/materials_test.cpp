#include <catch2/catch.hpp>

#include <cmath>

#include "test_gltf.h"
#include "verve/gl_asset_gen/textures/materials.h"

using namespace verve::gl_asset_gen;

namespace {

// The plan of `material`, material 0 of the test quad, whose texture 0 is the 1x1 PNG.
MaterialPlan plan_on_textured_quad(const nlohmann::json& material) {
    auto j = test::quad_document({}, 0);
    j["materials"] = nlohmann::json::array({material});
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    return plan_material(*doc, 0, r);
}

}  // namespace

TEST_CASE("KHR_texture_transform matrix is T * R * S", "[materials]") {
    const auto m = texture_transform_matrix({0.5, 0.25}, M_PI / 2, {2, 3});
    std::vector<float> uv{1, 0, 0, 1};
    apply_uv_transform(uv, m);
    // (1, 0): scaled (2, 0), rotated by R = [cos sin; -sin cos] -> (0, -2), offset -> (0.5, -1.75).
    CHECK(uv[0] == Approx(0.5));
    CHECK(uv[1] == Approx(-1.75));
    // (0, 1): scaled (0, 3), rotated -> (3, 0), offset -> (3.5, 0.25).
    CHECK(uv[2] == Approx(3.5));
    CHECK(uv[3] == Approx(0.25));
}

TEST_CASE("factors, alpha, emissive strength and a shared transform", "[materials]") {
    const nlohmann::json tt = {{"KHR_texture_transform", {{"scale", {2, 2}}}}};
    const nlohmann::json material = {{"pbrMetallicRoughness",
                                      {{"baseColorFactor", {0.5, 0.25, 1, 0.75}},
                                       {"metallicFactor", 0.1},
                                       {"roughnessFactor", 0.2},
                                       {"baseColorTexture", {{"index", 0}, {"extensions", tt}}}}},
                                     {"emissiveTexture", {{"index", 0}, {"extensions", tt}}},
                                     {"emissiveFactor", {1, 0.5, 0}},
                                     {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}},
                                     {"alphaMode", "MASK"},
                                     {"alphaCutoff", 0.3},
                                     {"doubleSided", true}};
    const auto plan = plan_on_textured_quad(material);
    const auto& m = plan.material;
    CHECK(m.base_color_factor[1] == 0.25f);
    CHECK(m.metallic_factor == Approx(0.1));
    CHECK(m.roughness_factor == Approx(0.2));
    CHECK(m.emissive_strength == 4.0f);
    CHECK(m.alpha_mode == verve::vmesh::AlphaMode::Mask);
    CHECK(m.alpha_cutoff == Approx(0.3));
    CHECK(m.double_sided);
    CHECK(plan.texture[0] == 0);
    CHECK(plan.texture[3] == 0);
    CHECK(plan.texture[2] == -1);
    REQUIRE(plan.baked_transform);  // both textured slots share one transform: it goes into the UVs
    CHECK((*plan.baked_transform)[0] == 2.0f);
    CHECK(m.slots[0].matrix == std::array<float, 6>{1, 0, 0, 1, 0, 0});
}

TEST_CASE("different transforms per slot are kept per slot", "[materials]") {
    const auto plan = plan_on_textured_quad(
        {{"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}}}}}}}}},
         {"normalTexture", {{"index", 0}}}});
    CHECK_FALSE(plan.baked_transform);
    CHECK(plan.material.slots[0].matrix[4] == 0.5f);
    CHECK(plan.material.slots[2].matrix[4] == 0.0f);
}
