// Test helper: the luminance of a cube map's integral over the sphere (the energy the prefilter
// must keep at every level).
#pragma once

#include "verve/gen_demo_hdr/cube.h"

namespace verve::ibl::test {

inline double luminance_energy(const CubeMap& c) {
    const auto e = cube_integral(c);
    return 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
}

}  // namespace verve::ibl::test
