// The compile options of gl_asset_gen (what changes the output bytes), shared by the compile
// command and batch, which passes them on to every asset (and writes them into --emit-ninja
// actions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen::cli {

struct CompileFlags {
    std::uint32_t max_texture_size = 0;
    std::string texture_encoding = "webp";
    bool no_optimize = false;
    bool flatten = false;
    bool keep_submeshes = false;
    bool keep_nodes = false;
    bool strict = false;
    std::string morph_precision = "f16";
    std::uint32_t morph_atlas_width = 2048;
    bool fsync = false;
    // Compact geometry (geometry_options.h): level and bits ("auto" = fewest bits within the budget).
    std::string geometry = "compressed";
    std::string position_bits = "auto";
    std::uint32_t normal_bits = 8;
    std::uint32_t tangent_bits = 8;
    std::string uv_bits = "auto";
    std::uint32_t color_bits = 8;
};

// --max-texture-size N, --texture-encoding raw|png|webp[:QUALITY], --no-optimize, --flatten-instances,
// --keep-submeshes, --strict, --morph-precision f16|f32,
// --morph-atlas-width N, --fsync, --geometry raw|quantized|compressed, --position-bits auto|8..16,
// --normal-bits 8|16, --tangent-bits 8|16, --uv-bits auto|8..16, --color-bits 8|16.
void add_compile_flags(CLI::App& app, CompileFlags& flags);
void apply_compile_flags(const CompileFlags& flags, Options& options);
// The flags as command-line words, in a fixed order (deterministic actions).
std::vector<std::string> compile_flag_words(const CompileFlags& flags);

}  // namespace verve::gl_asset_gen::cli
