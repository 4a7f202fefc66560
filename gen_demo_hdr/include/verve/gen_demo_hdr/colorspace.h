// Input colour spaces into the working space, linear Rec.709 primaries with a D65 white (the
// primaries of sRGB and of the WebGL2 runtime's framebuffer), applied through OpenColorIO.
//
// Which space an input is in: `--input-colorspace NAME` when given; otherwise the file's
// metadata: an OpenEXR `chromaticities` attribute (converted exactly from its primaries and white),
// or OpenImageIO's `oiio:ColorSpace` when it names a space below; otherwise linear Rec.709 (what
// Radiance .hdr files and most HDR captures hold). Names (case-insensitive):
//   lin_rec709 (also linear, scene_linear, lin_srgb, srgb_linear)   no conversion
//   acescg (AP1 primaries, ACES white)   aces2065-1 (AP0)   lin_rec2020   lin_p3d65
//   srgb  (the sRGB transfer function on Rec.709 primaries: decoded to linear)
// The matrices are built from the primaries (SMPTE RP 177-1993, "Derivation of Basic Television
// Color Equations", section 3.3) with a Bradford chromatic adaptation where the white points
// differ (K. M. Lam, 1985; the matrix as given in ICC.1:2010 annex E).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "verve/gen_demo_hdr/image.h"
#include "verve/gen_demo_hdr/result.h"

namespace verve::ibl {

// CIE xy chromaticities: red, green, blue, white.
using Chromaticities = std::array<double, 8>;
inline constexpr Chromaticities kRec709 = {0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290};

struct ColorSpace {
    std::string name;  // as reported ("lin_rec709", "acescg", "exr_chromaticities", ...)
    Chromaticities primaries = kRec709;
    bool srgb_encoded = false;  // decode the sRGB transfer function first
};

// The named space, or nullopt for an unknown name.
std::optional<ColorSpace> color_space_by_name(std::string_view name);

// The 3x3 matrix (row-major) taking linear RGB of `from` to linear Rec.709.
std::array<double, 9> to_rec709_matrix(const Chromaticities& from);

// Converts `image` in place from `space` into the working space through an OpenColorIO CPU
// processor (in the I/O module, loaded on first use). A no-op for linear Rec.709.
Result<bool> convert_to_working_space(Image& image, const ColorSpace& space);

}  // namespace verve::ibl
