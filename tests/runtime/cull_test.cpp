#include <catch2/catch.hpp>

#include "verve/runtime/camera.h"
#include "verve/runtime/cull.h"

using namespace verve::runtime;

TEST_CASE("frustum planes keep boxes in view and drop boxes behind, beside and beyond", "[cull]") {
    Camera cam;  // looks at the origin from yaw 30, pitch -20, distance 3
    const Mat4 vp = multiply(projection_matrix(cam, 1.0f), view_matrix(cam));
    const Frustum f = frustum_from_matrix(vp);
    CHECK(box_visible(f, {-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}));
    const Vec3 eye = eye_position(cam);
    const Vec3 behind = eye + normalize(eye - cam.target) * 5.0f;
    CHECK_FALSE(box_visible(f, behind - Vec3{0.1f, 0.1f, 0.1f}, behind + Vec3{0.1f, 0.1f, 0.1f}));
    CHECK_FALSE(box_visible(f, {500, -1, -1}, {501, 1, 1}));
    CHECK_FALSE(box_visible(f, {0, 0, -1000}, {1, 1, -999}));  // past the far plane along -z? any side
    // A huge box containing the camera is visible.
    CHECK(box_visible(f, {-1000, -1000, -1000}, {1000, 1000, 1000}));
}

TEST_CASE("auto camera frames the bounds looking slightly down", "[camera]") {
    Bounds b;
    b.min = {-1, 0, -1};
    b.max = {1, 2, 1};
    const Camera c = auto_camera(b, 1.0f);
    CHECK(c.pitch_deg < 0);
    CHECK(c.pitch_deg > -45);
    CHECK(eye_position(c).y > b.center().y);
    const Mat4 vp = multiply(projection_matrix(c, 1.0f), view_matrix(c));
    // Every corner projects inside the view.
    for (int i = 0; i < 8; ++i) {
        const std::array<float, 4> p{i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z,
                                     1};
        const auto q = transform(vp, p);
        CHECK(std::abs(q[0] / q[3]) < 1);
        CHECK(std::abs(q[1] / q[3]) < 1);
        CHECK(std::abs(q[2] / q[3]) < 1);
    }
}
