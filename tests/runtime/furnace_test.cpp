// The white furnace: under a uniform environment of radiance L, a white sphere of any roughness,
// metal or dielectric, must reflect exactly L (energy conservation with the multiple-scattering
// compensation of the IBL). Tonemapping off, so the sRGB output decodes to linear radiance.
#include <catch2/catch.hpp>

#include <cmath>

#include "render_support.h"
#include "test_scenes.h"

using namespace verve;
using namespace verve::runtime;

namespace {

constexpr int kColumns = 6;
constexpr float kRadiance = 0.5f;

FrameOptions furnace_frame() {
    FrameOptions f;
    f.width = 192;
    f.height = 80;
    f.camera.yaw_deg = 0;
    f.camera.pitch_deg = 0;
    f.camera.distance = 4.2f;
    f.camera.near = 1;
    f.camera.far = 10;
    f.lights = {};
    f.tonemap = false;
    return f;
}

// Largest relative error over a disc of sample points on each sphere's visible face.
struct SphereError {
    float worst = 0;
    int samples = 0;
};

SphereError measure(Renderer& r, const FrameOptions& f, const vmesh::Mesh& mesh, const Image& img, int sphere) {
    SphereError e;
    const auto& aabb_min = mesh.nodes[static_cast<std::size_t>(sphere)].aabb_min;
    const Vec3 centre{aabb_min[0] + 0.4f, aabb_min[1] + 0.4f, 0};
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j) {
            const float u = 0.3f * static_cast<float>(i) / 3, v = 0.3f * static_cast<float>(j) / 3;
            if (u * u + v * v > 0.09f) continue;
            // A point on the front of the sphere (radius 0.4), up to 0.75 of the radius off-centre.
            const Vec3 p{centre.x + u, centre.y + v, std::sqrt(0.16f - u * u - v * v)};
            const auto [x, y] = test::project(f, p);
            auto id = r.pick(f, x, y);
            REQUIRE(id.ok());
            REQUIRE(*id == sphere);  // the sample is on this sphere
            const std::uint8_t* px = img.pixel(x, y);
            for (int c = 0; c < 3; ++c)
                e.worst = std::max(e.worst, std::abs(srgb_to_linear(px[c]) - kRadiance) / kRadiance);
            ++e.samples;
        }
    return e;
}

}  // namespace

TEST_CASE("white furnace: spheres of roughness 0..1, metal and dielectric, within 2%", "[gl][furnace]") {
    Scene scene = test::scene_of(test::furnace_spheres(kColumns), kRadiance);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    const FrameOptions f = furnace_frame();
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    for (int s = 0; s < 2 * kColumns; ++s) {
        const SphereError e = measure(**r, f, scene.mesh, *img, s);
        INFO("sphere " << s << " metallic " << scene.mesh.materials[static_cast<std::size_t>(s)].metallic_factor
                       << " roughness " << scene.mesh.materials[static_cast<std::size_t>(s)].roughness_factor
                       << ": worst relative error " << e.worst << " over " << e.samples << " pixels");
        CHECK(e.samples > 20);
        CHECK(e.worst < 0.02f);
    }
}

TEST_CASE("white furnace control: a grey dielectric is visibly darker than the furnace", "[gl][furnace]") {
    // The test above could pass by drawing nothing; this control shows the spheres are shaded.
    vmesh::Mesh mesh = test::furnace_spheres(kColumns);
    for (vmesh::Material& m : mesh.materials) m.base_color_factor = {0.5f, 0.5f, 0.5f, 1};
    Scene scene = test::scene_of(std::move(mesh), kRadiance);
    auto r = Renderer::create(scene);
    REQUIRE(r.ok());
    const FrameOptions f = furnace_frame();
    auto img = (*r)->render(f);
    REQUIRE(img.ok());
    for (int s = kColumns; s < 2 * kColumns; ++s) {
        const SphereError e = measure(**r, f, scene.mesh, *img, s);
        CHECK(e.worst > 0.2f);
    }
}
