// .venv: a prefiltered environment for image-based lighting (docs/formats/venv.md).
//
// A GGX-prefiltered specular cube mip chain in RGBA16F (level 0 is the mirror level), the diffuse
// irradiance as 9 RGB spherical-harmonic coefficients, an optional split-sum DFG table, the sample
// counts used and whether the fast build made it. The format is the same for fast and full builds.
// Version 1.1 adds a radiance scale (the specular texels times it are the radiance), so that
// environments brighter than RGBA16F's 65504 keep their energy; 1.0 files (no scale) are read as
// scale 1. Version 1.2 adds the ENVX chunk (which 1.1 readers skip, as any newer minor's chunk):
// the smallest face size of the chain (which may stop above 1 x 1), what a texel holds (the
// value at its centre direction, or, in 1.0/1.1 files, the mean over its footprint) and which
// masking term the DFG table was integrated with (1.0/1.1: Smith-Schlick; 1.2: height-correlated
// Smith, formats/dfg.h); older files are read with those values.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "verve/formats/container.h"
#include "verve/formats/error.h"

namespace verve::venv {

inline constexpr fmt::FourCC kMagic = fmt::fourcc("VENV");
inline constexpr fmt::FormatVersion kVersion{1, 2};

// How the shader picks a level for a perceptual roughness r (documented in venv.md):
enum class RoughnessMapping : std::uint32_t {
    // level i holds roughness i / (levels - 1); the shader samples lod = r * (levels - 1). The
    // chain may stop above 1 x 1 (min_face_size): roughness 1 is then the level of that size.
    Linear = 1,
};
std::string_view roughness_mapping_name(RoughnessMapping m);  // "linear"

// What a specular texel holds (venv 1.2 records it; 1.0 and 1.1 files are FootprintMean).
enum class LevelTexels : std::uint32_t {
    FootprintMean = 0,  // the solid-angle mean of the prefiltered radiance over the texel
    CentreValue = 1,    // the prefiltered radiance in the direction of the texel's centre
};
std::string_view level_texels_name(LevelTexels t);  // "footprint_mean", "centre_value"

// The masking-shadowing term the DFGL table was integrated with (1.0 and 1.1 files:
// SmithSchlick). Runtimes use a table only when it is HeightCorrelatedSmith (their direct BRDF's
// term, formats/dfg.h), else integrate that one themselves, so a scene renders the same whether its
// file carries a table or not.
enum class DfgGeometry : std::uint32_t {
    SmithSchlick = 1,           // Schlick's approximation with k = alpha / 2 (Karis 2013)
    HeightCorrelatedSmith = 2,  // Heitz 2014, eq. 99 (formats/dfg.h)
};
std::string_view dfg_geometry_name(DfgGeometry g);  // "smith_schlick", "height_correlated_smith"

enum class ShConvention : std::uint32_t {
    // Real SH basis Y_lm to band 2, order (0,0) (1,-1) (1,0) (1,1) (2,-2) (2,-1) (2,0) (2,1) (2,2),
    // already convolved with the clamped cosine and divided by pi: the diffuse radiance of a white
    // Lambertian surface with normal n is sum_i sh[i] * Y_i(n).
    LambertRadiance = 1,
};
std::string_view sh_convention_name(ShConvention c);  // "lambert_radiance"

// Cube faces in GL order: +X, -X, +Y, -Y, +Z, -Z; texel rows top first as GL uploads them.
inline constexpr std::size_t kFaceCount = 6;

struct Level {
    std::uint32_t size = 0;     // face width = height = max(1, face_size >> level)
    float roughness = 0;        // perceptual roughness this level is filtered for
    std::uint32_t samples = 0;  // samples per texel used by the prefilter (0: exact integration)
    // 6 faces * size * size * 4 half floats (RGBA, A = 1), faces in GL order.
    std::vector<std::uint16_t> texels;
};

// What the prefilter saw in its input (before sanitising).
struct SourceStats {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::uint32_t nan_count = 0;       // texels with a NaN channel (replaced by 0)
    std::uint32_t inf_count = 0;       // texels with an infinite channel
    std::uint32_t negative_count = 0;  // texels with a negative channel (clamped to 0)
    float max_luminance = 0;           // after sanitising
    float mean_luminance = 0;          // solid-angle weighted, after sanitising
    float clamp_luminance = 0;         // the --clamp value, 0 when not clamped
};

struct DfgLut {  // split-sum (scale, bias) table: x = N.V, y = perceptual roughness
    std::uint32_t size = 0;
    std::vector<std::uint16_t> texels;  // size * size * 2 half floats (RG)
};

struct Environment {
    std::uint32_t face_size = 0;  // level 0 face size
    bool fast = false;            // built with the fast-IBL sample counts
    RoughnessMapping mapping = RoughnessMapping::Linear;
    // Radiance = stored specular texel * radiance_scale (> 0, finite, and 65504 * radiance_scale
    // finite in float). 1 for 1.0 files. The SH coefficients and the DFG table are not scaled.
    float radiance_scale = 1;
    std::uint16_t minor_version = kVersion.minor;         // read(): the file's (0, 1 or 2); write() writes kVersion
    LevelTexels level_texels = LevelTexels::CentreValue;  // 1.0 / 1.1 files: FootprintMean
    DfgGeometry dfg_geometry = DfgGeometry::HeightCorrelatedSmith;  // 1.0 / 1.1 files: SmithSchlick
    std::vector<Level> levels;
    ShConvention sh_convention = ShConvention::LambertRadiance;
    float sh_window = 0;  // strength of the ringing window applied to band 2 (0: none)
    std::array<std::array<float, 3>, 9> sh{};
    SourceStats source;
    DfgLut dfg;  // size 0: not stored
};

// The face size of the roughest (last) level: max(1, face_size >> (levels - 1)). venv 1.2 stores it
// (ENVX min_face_size) and the reader checks it against the level count.
std::uint32_t min_face_size(const Environment& env);
// The lod a shader samples for perceptual roughness 1 (RoughnessMapping::Linear: levels - 1):
// lod = roughness * max_lod(env). 0 for a single level.
float max_lod(const Environment& env);

fmt::Result<std::vector<std::uint8_t>> write(const Environment& env);
fmt::Result<Environment> read(std::span<const std::uint8_t> file);
fmt::Result<void> validate(const Environment& env);

inline constexpr std::size_t kHeaderRecordSize = 64;
inline constexpr std::size_t kExtensionRecordSize = 16;  // ENVX, 1.2
inline constexpr std::size_t kLevelRecordSize = 16;
inline constexpr std::size_t kShRecordSize = 108;
inline constexpr std::uint32_t kMaxFaceSize = 8192;

}  // namespace verve::venv
