// Helpers of the GL tests: a scene around a test mesh, world-to-pixel projection, luminance.
#pragma once

#include <cmath>

#include "verve/runtime/renderer.h"

namespace verve::runtime::test {

inline Scene scene_of(vmesh::Mesh mesh, float env_radiance = 0.5f) {
    Scene s;
    s.mesh = std::move(mesh);
    s.environment = constant_environment(env_radiance, 8);
    return s;
}

// A square test frame of `size` pixels looking at `target` (512^2 shadow map).
inline FrameOptions frame_at(float yaw, float pitch, float distance, Vec3 target, std::uint32_t size) {
    FrameOptions f;
    f.width = f.height = size;
    f.camera.yaw_deg = yaw;
    f.camera.pitch_deg = pitch;
    f.camera.distance = distance;
    f.camera.target = target;
    f.shadow_map_size = 512;
    return f;
}

// The pixel (x right, y down) where a world point lands.
inline std::pair<std::uint32_t, std::uint32_t> project(const FrameOptions& f, Vec3 p) {
    const float aspect = static_cast<float>(f.width) / static_cast<float>(f.height);
    const Mat4 vp = multiply(projection_matrix(f.camera, aspect), view_matrix(f.camera));
    const auto q = transform(vp, {p.x, p.y, p.z, 1});
    const float x = (q[0] / q[3] + 1) * 0.5f * static_cast<float>(f.width);
    const float y = (1 - q[1] / q[3]) * 0.5f * static_cast<float>(f.height);
    return {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)};
}

// Linear luminance (Rec. 709) of an sRGB pixel.
inline float luminance(const Image& img, std::uint32_t x, std::uint32_t y) {
    const std::uint8_t* p = img.pixel(x, y);
    return 0.2126f * srgb_to_linear(p[0]) + 0.7152f * srgb_to_linear(p[1]) + 0.0722f * srgb_to_linear(p[2]);
}

}  // namespace verve::runtime::test
