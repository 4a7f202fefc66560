// The integral over the sphere of a cube map's texels, per channel, given how to read a texel:
// shared by cube_integral (float texels of a CubeMap) and the pipeline's energy check of the
// stored half levels, so that both sum the same way and an encoded level's energy is, bit for bit,
// cube_integral of its decoded cube. Private to gen_demo_hdr/src.
#pragma once

#include <tbb/parallel_for.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl::detail {

// Sum of texel(face, i, channel) * solid angle over the 6 faces of size n, i the texel's index
// within its face (row-major). One task per face, then the faces added in order: the same doubles
// whatever the thread count.
template <class Texel>
std::array<double, 3> sphere_integral(std::uint32_t n, const Texel& texel) {
    const std::vector<double>& omega = face_solid_angles_double(n);
    std::array<std::array<double, 3>, kFaces> faces{};
    tbb::parallel_for(0, kFaces, [&](int f) {
        std::array<double, 3> sum{0, 0, 0};
        for (std::size_t i = 0; i < omega.size(); ++i)
            for (std::size_t c = 0; c < 3; ++c) sum[c] += double(float(texel(f, i, c))) * omega[i];
        faces[std::size_t(f)] = sum;
    });
    std::array<double, 3> sum{0, 0, 0};
    for (const auto& f : faces)
        for (std::size_t c = 0; c < 3; ++c) sum[c] += f[c];
    return sum;
}

}  // namespace verve::ibl::detail
