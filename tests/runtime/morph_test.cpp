#include <catch2/catch.hpp>

#include "test_scenes.h"
#include "verve/runtime/morph.h"

using namespace verve;
using namespace verve::runtime;

TEST_CASE("at most 8 influences, the largest |weight|, defaults where no weight is given", "[morph]") {
    vmesh::Mesh mesh = test::morph_cube();
    vmesh::Submesh& s = mesh.submeshes[0];
    s.morph_target_count = 10;
    mesh.morph.targets.assign(10, {"", 0.0f, 0.0f});
    mesh.morph.targets[9].default_weight = 0.05f;
    const std::vector<float> w{0.1f, -0.9f, 0, 0.3f, 0.2f, 0.5f, 0.6f, 0.7f, 0.8f};  // target 9: default
    const auto a = active_influences(mesh, s, w);
    REQUIRE(a.size() == 8);
    CHECK(a[0].target == 1);
    CHECK(a[0].weight == -0.9f);
    CHECK(a[1].target == 8);
    for (const MorphInfluence& i : a) {
        CHECK(i.target != 2);  // zero weight
        CHECK(i.target != 9);  // 0.05 is the smallest of nine non-zero weights
    }
    CHECK(active_influences(mesh, s, std::vector<float>(10, 0.0f)).empty());
    const auto defaults = active_influences(mesh, s, {});
    REQUIRE(defaults.size() == 1);
    CHECK(defaults[0].target == 9);
}

TEST_CASE("named morph weights: by target name (every record of it) or record index", "[morph]") {
    vmesh::Mesh mesh = test::morph_cube();
    mesh.morph.targets = {{"smile", 0.25f, 0}, {"blink", 0.5f, 0}, {"smile", 0.25f, 0}};
    std::vector<float> w;
    std::string error;
    REQUIRE(named_morph_weights(mesh, {{"smile", 1.0f}}, w, error));
    CHECK(w == std::vector<float>{1.0f, 0.5f, 1.0f});  // both nodes' "smile", "blink" keeps its default
    REQUIRE(named_morph_weights(mesh, {{"1", -2.0f}, {"2", 0.0f}}, w, error));
    CHECK(w == std::vector<float>{0.25f, -2.0f, 0.0f});
    CHECK_FALSE(named_morph_weights(mesh, {{"frown", 1.0f}}, w, error));
    CHECK(error.find("frown") != std::string::npos);
    CHECK_FALSE(named_morph_weights(mesh, {{"3", 1.0f}}, w, error));
}
