// gen_demo_hdr as one library call: input (a file or the built-in studio) -> venv::Environment,
// with the diagnostics and the per-stage report. The command line, the tests and the benchmark
// all call `build_environment`.
//
// Stages: load (rgbe.h for .hdr, else OpenImageIO) -> colour space (OpenColorIO, colorspace.h) ->
// sanitise (NaN, Inf, negatives, counted) -> optional luminance clamp -> range ceiling -> cube
// (equirect resampling or a cube layout, projection.h) -> source mips -> each level (prefilter.h)
// -> radiance scale -> RGBA16F -> SH (sh.h) -> DFG (dfg.h) -> optional reference comparison
// (reference.h).
//
// RGBA16F never holds an Inf, and bright environments do not lose energy: the venv 1.1 radiance
// scale (radiance_scale_for, a power of two) divides every stored texel so that the brightest
// channel of every level is at most 65504 / 2; the runtime multiplies it back. Environments that
// fit RGBA16F as they are keep scale 1. encode_level keeps a second guard for callers that pass
// a smaller scale: a texel still above 65504 is scaled down to it (hue kept) and its excess energy
// spread onto its in-face neighbours (a 1 x 1 face is clipped); the report counts such texels
// (none with the pipeline's scale). Inputs beyond 64 x 65504 (~4.2e6) are first compressed by
// luminance to that ceiling (counted, with an OutOfRange warning): it keeps every float sum of the
// prefilter far from overflow and the scale within 2^11.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/formats/venv.h"
#include "verve/gen_demo_hdr/image.h"
#include "verve/gen_demo_hdr/prefilter.h"
#include "verve/gen_demo_hdr/procedural.h"
#include "verve/gen_demo_hdr/result.h"

namespace verve::ibl {

// Immutable options of one run.
struct Options {
    std::optional<std::filesystem::path> input;         // none: the built-in studio
    std::string input_display;                          // the input path as the user typed it
    std::uint32_t face_size = 256;                      // level 0 face size, a power of two, 1..8192
    std::uint32_t min_face_size = kDefaultMinFaceSize;  // the chain's smallest face (prefilter.h)
    bool fast = false;                                  // the fast IBL sample counts
    std::string input_colorspace;                       // "" : from the file's metadata, else lin_rec709
    float clamp_luminance = 0;                          // > 0: compress texels above this luminance
    StudioOptions studio;                               // for the built-in studio
    std::uint32_t studio_height = 512;                  // studio equirect resolution (2h x h)
    bool compare_reference = false;                     // fill LevelReport's error fields (slow)
    bool measure_energy = true;                         // fill the energy errors (LevelReport::energy_error,
                                                        // Report::resample_energy_error): a pass over every
                                                        // stored level, ~10% of a fast build; the command
                                                        // line asks only with --report
    std::uint32_t reference_texels = 1024;              // texels per level compared (see reference.h)
    std::optional<Quality> quality;                     // overrides full/fast (benchmarks)
    bool keep_source = false;                           // keep the prefilter source in Built (benchmarks)
    bool keep_image = true;                             // keep the sanitised image in Built::source; false
                                                        // frees it once the cube is made, so that later
                                                        // stages reuse its memory instead of fresh pages
                                                        // (the command keeps it only for --write-source)
};

struct LevelReport {
    std::uint32_t size = 0;
    float roughness = 0;
    Method method = Method::Copy;
    std::uint32_t samples = 0;
    std::uint32_t brute_source = 0;
    double seconds = 0;
    double cpu_seconds = 0;
    double energy_error = 0;          // (E_level - E_source) / E_source, luminance, as stored
    std::uint64_t half_overflow = 0;  // texels above 65504 whose excess was spread
    bool has_error = false;           // the reference fields below are filled
    double rel_rmse = 0;
    double p999_stops = 0;
    std::uint32_t texels_compared = 0;
    std::uint32_t reference_source_size = 0;
    double reference_seconds = 0;
};

struct Stage {
    std::string name;
    double seconds;      // wall clock
    double cpu_seconds;  // process CPU time, all threads (what a loaded machine does not inflate)
};

struct Report {
    std::string input;  // display name or "studio"
    std::string layout;
    std::string colorspace;  // the space converted from
    std::uint32_t width = 0, height = 0;
    std::uint32_t source_face_size = 0;
    SanitizeCounts sanitized;
    std::uint64_t clamped = 0;           // texels compressed by --clamp
    std::uint64_t range_compressed = 0;  // texels compressed to the range ceiling (64 x 65504)
    double source_energy = 0;            // luminance integral of the source cube (after sanitising)
    double resample_energy_error = 0;    // equirect inputs: cube vs exact equirect integral
    float radiance_scale = 1;            // the venv's (stored texel x scale = radiance)
    bool fast = false;
    float sh_window = 0;
    std::vector<Stage> stages;
    std::vector<LevelReport> levels;
    double total_seconds = 0;
    double total_cpu_seconds = 0;
};

struct Built {
    venv::Environment env;
    Report report;
    std::vector<diag::Diagnostic> diagnostics;                // warnings (sanitised texels, clamping, ...)
    Image source;                                             // the equirect or layout image after sanitising
                                                              // (empty unless options.keep_image)
    std::shared_ptr<const PrefilterSource> prefilter_source;  // with options.keep_source
};

// Runs every stage. Errors: Io (unreadable input), InvalidInput (a shape that is neither an
// equirect nor a cube layout), CommandLine (bad options: face size, colour space, clamp),
// Internal. Deterministic: the environment does not depend on the thread count (the caller may
// run it inside a tbb::task_arena to limit threads).
Result<Built> build_environment(const Options& options);

// The quality a run uses: options.quality, else fast_quality() or full_quality().
Quality quality_of(const Options& options);

// The venv 1.1 radiance scale for levels whose largest channel is `max_channel`: the smallest
// power of two >= 1 that brings it to at most 65504 / 2 (so 1, the 1.0 behaviour, for any
// environment RGBA16F holds as it is). A power of two keeps the division exact.
float radiance_scale_for(float max_channel);

// Float radiance -> RGBA16F texels (radiance / radiance_scale) of one level, never Inf (see the
// file comment). Returns the count of texels that still exceeded 65504 after the scale (none
// with radiance_scale_for's scale).
// `largest`, when given, is an upper bound of the level's channels (the pipeline's max_value of
// all levels): the scan for texels above the limit is skipped when even it stays below (the scan
// cannot find one then; with radiance_scale_for's scale it never can).
std::uint64_t encode_level(const CubeMap& level, float radiance_scale, std::vector<std::uint16_t>& texels,
                           std::optional<float> largest = std::nullopt);
// Stored texels -> radiance (times `radiance_scale`, the file's).
CubeMap decode_level(const venv::Level& level, float radiance_scale);

}  // namespace verve::ibl
