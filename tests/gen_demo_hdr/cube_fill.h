// Test helper: an n^2 cube map whose every texel holds a function of its centre's direction (the
// analytic environments the tests integrate against closed forms).
#pragma once

#include <cstdint>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl::test {

// `radiance(direction)` returns the texel's RGB (a Vec3), evaluated once per texel centre.
template <class F>
CubeMap cube_of(std::uint32_t n, F&& radiance) {
    CubeMap c(n);
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const Vec3 rgb = radiance(texel_direction(f, n, x, y));
                float* p = &c.rgb[c.texel_index(f, x, y)];
                p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
            }
    return c;
}

}  // namespace verve::ibl::test
