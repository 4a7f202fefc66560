// The built-in procedural studio environment, so the demo runs without any input file.
//
// A dim studio: a floor-to-ceiling gradient, a large warm key soft box, a cool fill soft box, two
// thin rim strips and, optionally, a small sun. Radiance is linear Rec.709, in the same units as
// a typical HDR capture (the key soft box is about 8, the sun 5e4 over a 0.54 degree disc).
// Soft boxes are rounded rectangles in (azimuth, elevation) with a smooth falloff at the edge.
#pragma once

#include <cstdint>

#include "verve/gen_demo_hdr/cube.h"
#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

struct StudioOptions {
    bool sun = false;  // add a 0.54 degree sun of luminance about 5e4
};

// The radiance seen in unit direction d.
Vec3 studio_radiance(const Vec3& d, const StudioOptions& options);

// The studio as a 2h x h equirect image (2 x 2 supersampled per texel); multi-threaded (rows),
// deterministic.
Image render_studio(std::uint32_t height, const StudioOptions& options);

}  // namespace verve::ibl
