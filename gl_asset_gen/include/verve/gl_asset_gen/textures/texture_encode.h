// Texture encodings (--texture-encoding): how each baked texture is stored.
//
// - raw: RGBA8, every level (build_texture's chain).
// - png: level 0 as a lossless PNG; the reader regenerates levels 1.. with texture_mips.h's filter.
// - webp[:Q] (default): level 0 as WebP, the rest regenerated like png. Colour maps (base, emissive)
//   are lossy at quality Q. Data maps take the first of quality Q - kDataQualityStep, quality Q and
//   lossless whose measured level-0 error is within their budget: normal maps kNormalBudgetDegrees
//   (RMS angle between the decoded and the baked unit vectors; 8-bit storage alone gives ~0.3
//   degrees), metallic-roughness and occlusion kDataBudgetPsnr (PSNR over RGB: an RMS error of
//   at most 6.4/255 = 0.025 of roughness, metalness or occlusion).
//   Small images (at most kTryBothTexels texels) are also tried lossless, and the smaller file
//   that meets the budget is kept. An edge over 16383 (WebP's limit) is stored as PNG.
//
// Levels are regenerated rather than stored because the regenerated levels, filtered from the
// decoded level 0, are at least as close to the raw baked levels as a separately encoded level of
// the same quality, at no bytes (measured per level by measure_levels; docs/benchmarks.md).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "verve/formats/error.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/options.h"
#include "verve/gl_asset_gen/textures/textures.h"

namespace verve::gl_asset_gen {

inline constexpr double kNormalBudgetDegrees = 2.0;
inline constexpr double kDataBudgetPsnr = 32.0;
inline constexpr int kDataQualityStep = 20;
inline constexpr std::uint64_t kTryBothTexels = 256 * 256;

// PSNR over RGB (alpha left out: it is lossless in every encoding) and largest channel error of
// `a` against `reference`, two RGBA8 images of the same size.
struct Rgba8Error {
    double psnr = 0;
    std::uint32_t max_error = 0;
};
Rgba8Error rgba8_error(std::span<const std::uint8_t> a, std::span<const std::uint8_t> reference);

// RMS angle in degrees between the unit vectors (2c - 1, normalised) of two RGBA8 normal maps.
double normal_rms_degrees(std::span<const std::uint8_t> a, std::span<const std::uint8_t> reference);

// The stored texture of baked level 0 (`width` x `height` RGBA8) in `role` under options.texture_codec
// (not Raw), with `report` filled (except errors). Fails only when an encoder fails (out of memory).
fmt::Result<vmesh::Texture> encode_texture(const std::vector<std::uint8_t>& level0, std::uint32_t width,
                                           std::uint32_t height, ColorRole role, const Options& options,
                                           TextureReport& report);

// Fills report.errors: each level the reader would produce from `encoded` (its stored levels
// decoded, the rest regenerated) against `raw`'s (build_texture of the same image).
void measure_levels(const vmesh::Texture& encoded, const vmesh::Texture& raw, TextureReport& report);

}  // namespace verve::gl_asset_gen
