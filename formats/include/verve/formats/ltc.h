// ltc.bin: Linearly Transformed Cosines tables for GGX area lights (docs/formats/ltc.md).
//
// Two N x N tables of 4 channels, texel (a, t) at index a + N * t:
//   x axis: perceptual roughness r = a / (N - 1) (GGX alpha = r^2)
//   y axis: sqrt(1 - cos(theta_v)) = t / (N - 1)
// ltc1 holds the inverse LTC matrix entries (m00, m20, m02, m22) normalised by m11, ltc2 holds
// (magnitude, fresnel, form factor of the horizon-clipped sphere, 0); the form factor channel is
// indexed by its own axes (F.z / |F| * 0.5 + 0.5, |F|), not by the table axes (see docs/ltc.md).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "verve/formats/container.h"
#include "verve/formats/error.h"

namespace verve::ltc {

inline constexpr fmt::FourCC kMagic = fmt::fourcc("VLTC");
inline constexpr fmt::FormatVersion kVersion{1, 0};

enum class Encoding : std::uint32_t { Float32 = 1, Float16 = 2 };
std::string_view encoding_name(Encoding e);  // "float32", "float16"

// Axis and channel meanings, recorded in the file so a reader never guesses.
enum class RoughnessAxis : std::uint32_t { PerceptualRoughness = 1 };  // r = a/(N-1), alpha = r^2
enum class ThetaAxis : std::uint32_t { SqrtOneMinusCos = 1 };          // t/(N-1) = sqrt(1 - cos theta)
enum class Ltc1Layout : std::uint32_t { InverseM00M20M02M22 = 1 };
enum class Ltc2Layout : std::uint32_t { MagnitudeFresnelFormFactor = 1 };
std::string_view roughness_axis_name(RoughnessAxis a);             // "perceptual_roughness"
std::string_view theta_axis_name(ThetaAxis a);                     // "sqrt_one_minus_cos_theta"
std::array<std::string_view, 4> ltc1_channel_names(Ltc1Layout l);  // "m00", "m20", "m02", "m22"
std::array<std::string_view, 4> ltc2_channel_names(Ltc2Layout l);  // "magnitude", "fresnel", "form_factor", "zero"

// Fit quality of one cell, written by ltc_fit (optional).
struct CellStats {
    float lobe_error_node = 0;  // relative L1 lobe error at the node
    float lobe_error_mid = 0;  // the same at the cell midpoint (bilinear, as the GPU samples); 0 on the last row/column
    float magnitude_error = 0;  // absolute relative error of the magnitude against a high-sample reference
    float horizon_energy = 0;   // fraction of the fitted lobe below the horizon
};

struct Tables {
    std::uint32_t size = 0;  // N
    Encoding encoding = Encoding::Float32;
    RoughnessAxis roughness_axis = RoughnessAxis::PerceptualRoughness;
    ThetaAxis theta_axis = ThetaAxis::SqrtOneMinusCos;
    Ltc1Layout ltc1_layout = Ltc1Layout::InverseM00M20M02M22;
    Ltc2Layout ltc2_layout = Ltc2Layout::MagnitudeFresnelFormFactor;
    float min_alpha = 0;                     // the fit's clamp of GGX alpha (documented in ltc.md)
    float max_theta_deg = 90.0f;             // the fit's clamp of the view angle
    std::vector<std::array<float, 4>> ltc1;  // N * N, index a + N * t
    std::vector<std::array<float, 4>> ltc2;
    std::vector<CellStats> stats;  // N * N, or empty when not stored
};

// With Encoding::Float16 the writer stores halves: values are rounded to the nearest half.
fmt::Result<std::vector<std::uint8_t>> write(const Tables& tables);
fmt::Result<Tables> read(std::span<const std::uint8_t> file);
fmt::Result<void> validate(const Tables& tables);

inline constexpr std::size_t kHeaderRecordSize = 32;
inline constexpr std::size_t kCellStatsRecordSize = 16;
inline constexpr std::uint32_t kMaxSize = 1024;

}  // namespace verve::ltc
