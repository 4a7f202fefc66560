// build_environment: every stage of gen_demo_hdr in order (see pipeline.h).
#include "verve/gen_demo_hdr/pipeline.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <span>

#include "sphere_integral.h"
#include "verve/formats/half.h"
#include "verve/gen_demo_hdr/colorspace.h"
#include "verve/gen_demo_hdr/dfg.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/projection.h"
#include "verve/gen_demo_hdr/reference.h"
#include "verve/gen_demo_hdr/sh.h"

namespace verve::ibl {
namespace {

using Clock = std::chrono::steady_clock;

// A point in wall-clock and process CPU time (all threads).
struct Mark {
    Clock::time_point wall = Clock::now();
    std::clock_t cpu = std::clock();
};

double cpu_since(const Mark& m) {
    return double(std::clock() - m.cpu) / CLOCKS_PER_SEC;
}

double seconds_since(const Mark& m) {
    return std::chrono::duration<double>(Clock::now() - m.wall).count();
}

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// Wall and CPU time of work on one thread (a task beside others: the process's CPU clock would
// count theirs too).
struct StageTime {
    double seconds = 0, cpu_seconds = 0;
};

double thread_cpu_now() {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct ThreadMark {
    Clock::time_point wall = Clock::now();
    double cpu = thread_cpu_now();
    StageTime elapsed() const {
        return {std::chrono::duration<double>(Clock::now() - wall).count(), thread_cpu_now() - cpu};
    }
};

// Tasks that run beside the stages of build_environment; waited for on every way out (a
// task_group must not be destroyed with tasks still running).
struct BackgroundTasks {
    tbb::task_group group;
    BackgroundTasks() = default;
    BackgroundTasks(const BackgroundTasks&) = delete;
    BackgroundTasks& operator=(const BackgroundTasks&) = delete;
    ~BackgroundTasks() {
        try {
            group.wait();
        } catch (...) {  // only on the way out of an error already being returned or thrown
        }
    }
};

double lum3(const std::array<double, 3>& e) {
    return 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
}

constexpr float kInputCeiling = 64.0f * fmt::kHalfMax;

bool is_pow2(std::uint32_t v) {
    return v != 0 && (v & (v - 1)) == 0;
}

// Cube -> cube of another size by k x k solid-angle-weighted bilinear lookups per texel.
CubeMap resample_cube(const CubeMap& in, std::uint32_t size) {
    const CubeSampler s(std::vector<CubeMap>{in});
    const int k = std::clamp(int(std::ceil(2.0 * in.size / size)), 2, 8);
    CubeMap out(size, kUninitialised);  // every texel written below
    for (int f = 0; f < kFaces; ++f)
        for (std::uint32_t y = 0; y < size; ++y)
            for (std::uint32_t x = 0; x < size; ++x) {
                double acc[3] = {0, 0, 0}, wsum = 0;
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) {
                        const float a = 2.0f * (float(x) + (float(i) + 0.5f) / float(k)) / float(size) - 1.0f;
                        const float b = 2.0f * (float(y) + (float(j) + 0.5f) / float(k)) / float(size) - 1.0f;
                        const double r2 = 1.0 + double(a) * a + double(b) * b;
                        const double w = 1.0 / (r2 * std::sqrt(r2));
                        const Vec3 v = s.bilinear(face_direction(f, a, b), 0);
                        for (int c = 0; c < 3; ++c) acc[c] += w * v[std::size_t(c)];
                        wsum += w;
                    }
                float* q = &out.rgb[out.texel_index(f, x, y)];
                for (int c = 0; c < 3; ++c) q[c] = float(acc[c] / wsum);
            }
    return out;
}

std::string format_g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::uint32_t saturate32(std::uint64_t v) {
    return std::uint32_t(std::min<std::uint64_t>(v, 0xffffffffu));
}

}  // namespace

Quality quality_of(const Options& options) {
    if (options.quality) return *options.quality;
    return options.fast ? fast_quality() : full_quality();
}

namespace {

// Spreads the part of every texel above kHalfMax (scaled by its largest channel, chromaticity
// kept) onto its in-face neighbours, weighted by solid angle, until nothing exceeds it (the
// energy is kept; a 1e6 one-texel sun becomes a ~4 x 4 block of 65504). Returns the texels that
// overflowed. Deterministic: passes over the texels in a fixed order.
std::uint64_t diffuse_overflow(CubeMap& level) {
    const std::uint32_t n = level.size;
    const double limit = double(fmt::kHalfMax) * (1.0 - 1e-6);
    std::uint64_t touched = 0;
    for (std::size_t i = 0; i < level.texel_count(); ++i)
        touched += std::max({level.rgb[i * 3], level.rgb[i * 3 + 1], level.rgb[i * 3 + 2]}) > limit;
    if (touched == 0) return 0;  // the usual case: nothing to spread
    const std::vector<float> omega = face_solid_angles(n);
    // Hopeless when the mean radiance is itself near the limit (nowhere to spread): clip instead.
    const auto e = cube_integral(level);
    if (touched == 0 || n == 1 || std::max({e[0], e[1], e[2]}) / (4.0 * std::numbers::pi) > 0.25 * limit)
        return touched;
    for (int pass = 0; pass < 64; ++pass) {
        bool any = false;
        for (std::size_t i = 0; i < level.texel_count(); ++i) {
            float* p = &level.rgb[i * 3];
            const float m = std::max({p[0], p[1], p[2]});
            if (!(m > limit)) continue;
            any = true;
            const int f = int(i / (std::size_t(n) * n));
            const auto y = std::int64_t((i / n) % n), x = std::int64_t(i % n);
            std::size_t nb[8];
            int count = 0;
            double nb_omega = 0;
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    if ((dx == 0 && dy == 0) || x + dx < 0 || y + dy < 0 || x + dx >= n || y + dy >= n) continue;
                    const std::size_t j = level.texel_index(f, std::uint32_t(x + dx), std::uint32_t(y + dy)) / 3;
                    nb[count++] = j;
                    nb_omega += omega[j % (std::size_t(n) * n)];
                }
            const double keep = limit / m;
            const double o = omega[i % (std::size_t(n) * n)];
            for (int c = 0; c < 3; ++c) {
                const double excess_energy = double(p[c]) * (1.0 - keep) * o;
                p[c] = float(double(p[c]) * keep);
                for (int k = 0; k < count; ++k)
                    level.rgb[nb[k] * 3 + std::size_t(c)] += float(excess_energy / nb_omega);
            }
        }
        if (!any) break;
    }
    return touched;
}

// cube_integral(decode_level(level, scale)) without the decoded cube: the same float texels summed
// by the same sphere_integral, so the same doubles.
std::array<double, 3> stored_integral(const venv::Level& level, float radiance_scale) {
    const std::size_t face_texels = std::size_t(level.size) * level.size;
    return detail::sphere_integral(level.size, [&](int f, std::size_t i, std::size_t c) {
        return fmt::half_to_float(level.texels[(std::size_t(f) * face_texels + i) * 4 + c]) * radiance_scale;
    });
}

// The largest value (0 for none). In a function of its own, on locals: as a loop inside
// build_environment the running maximum lived on the stack (its address escapes into lambdas), a
// store-to-load chain per texel that cost ~4 ms of a 0.1 s build. Four running maxima break the
// dependency chain; max is exact, so the result is the same whatever the grouping.
float max_value_serial(std::span<const float> values) {
    float m[4] = {0, 0, 0, 0};
    std::size_t i = 0;
    for (; i + 4 <= values.size(); i += 4)
        for (std::size_t l = 0; l < 4; ++l) m[l] = std::max(m[l], values[i + l]);
    for (; i < values.size(); ++i) m[0] = std::max(m[0], values[i]);
    return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

// max_value_serial over chunks in parallel (it ran on the main thread alone between levels, ~6 M
// instructions of a 1k fast build); exact, so the same whatever the split.
float max_value(std::span<const float> values) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, values.size(), std::size_t(1) << 16), 0.0f,
        [&](const tbb::blocked_range<std::size_t>& r, float m) {
            return std::max(m, max_value_serial(values.subspan(r.begin(), r.size())));
        },
        [](float a, float b) { return std::max(a, b); });
}

// The largest luminance of RGB triples (0 for none), as max_value; in parallel (max is exact,
// so the split does not change it): it lies between reading the file and resampling.
float max_luminance(std::span<const float> rgb) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, rgb.size() / 3, std::size_t(1) << 15), 0.0f,
        [&](const tbb::blocked_range<std::size_t>& r, float m) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                m = std::max(m, luminance(rgb[i * 3], rgb[i * 3 + 1], rgb[i * 3 + 2]));
            return m;
        },
        [](float a, float b) { return std::max(a, b); });
}

}  // namespace

float radiance_scale_for(float max_channel) {
    // Half of 65504 leaves room for the rounding of the division and for a caller's filtering.
    constexpr float kTarget = 0.5f * fmt::kHalfMax;
    float scale = 1.0f;
    while (max_channel / scale > kTarget && scale < 0x1p100f) scale *= 2.0f;
    return scale;
}

std::uint64_t encode_level(const CubeMap& input, float radiance_scale, std::vector<std::uint16_t>& texels,
                           std::optional<float> largest) {
    const float inv = 1.0f / radiance_scale;  // a power of two: exact
    const double limit = double(fmt::kHalfMax) * (1.0 - 1e-6);
    // The usual case, nothing above the limit once scaled: converted from `input` as it is (a copy
    // of a 256^2 level, 4.7 MB, cost more than the conversion).
    // In parallel: a serial pass over every level (1.2 M floats for 256^2) sat in the critical path.
    // Skipped when the caller's bound says no texel can exceed the limit (rounding is monotone:
    // v <= largest gives v * inv <= largest * inv), which is always so inside the pipeline.
    bool over = false;
    if (!largest || !(double(*largest * inv) <= limit))
        over = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, input.rgb.size(), std::size_t(1) << 16), false,
            [&](const tbb::blocked_range<std::size_t>& r, bool any) {
                for (std::size_t i = r.begin(); i != r.end() && !any; ++i) any = input.rgb[i] * inv > limit;
                return any;
            },
            [](bool a, bool b) { return a || b; });
    CubeMap spread;
    std::uint64_t overflowed = 0;
    if (over) {
        spread = input;
        for (float& v : spread.rgb) v *= inv;
        overflowed = diffuse_overflow(spread);
    }
    const CubeMap& level = over ? spread : input;
    const float scale = over ? 1.0f : inv;
    texels.resize(level.texel_count() * 4);
    const std::uint16_t one = fmt::float_to_half(1.0f);
    // Texels are independent: converted in parallel.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, level.texel_count(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            float rgb[3] = {level.rgb[i * 3] * scale, level.rgb[i * 3 + 1] * scale, level.rgb[i * 3 + 2] * scale};
            // What diffusion could not place (1 x 1 faces, or a whole face above 65504): scale by
            // the largest channel so every channel is at most 65504 and rounds to a finite half.
            const float m = std::max({rgb[0], rgb[1], rgb[2]});
            if (m > fmt::kHalfMax) {
                const float s = fmt::kHalfMax / m;
                for (float& c : rgb) c = std::min(c * s, fmt::kHalfMax);
            }
            for (int c = 0; c < 3; ++c) texels[i * 4 + std::size_t(c)] = fmt::float_to_half(std::max(0.0f, rgb[c]));
            texels[i * 4 + 3] = one;
        }
    });
    return overflowed;
}

CubeMap decode_level(const venv::Level& level, float radiance_scale) {
    CubeMap out(level.size, kUninitialised);  // every texel written below
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.texel_count(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            for (int c = 0; c < 3; ++c)
                out.rgb[i * 3 + std::size_t(c)] =
                    fmt::half_to_float(level.texels[i * 4 + std::size_t(c)]) * radiance_scale;
    });
    return out;
}

Result<Built> build_environment(const Options& options) {
    const Mark start;
    const Quality quality = quality_of(options);
    Built built;
    Report& rep = built.report;
    const std::string who = options.input ? options.input_display : std::string("studio");
    rep.input = who;
    if (!is_pow2(options.face_size) || options.face_size > venv::kMaxFaceSize)
        return Error{diag::ExitCode::CommandLine, "BadFaceSize",
                     "--size " + std::to_string(options.face_size) + " is not a power of two in 1..8192"};
    if (!is_pow2(options.min_face_size) || options.min_face_size > venv::kMaxFaceSize)
        return Error{diag::ExitCode::CommandLine, "BadMinFaceSize",
                     "--min-size " + std::to_string(options.min_face_size) + " is not a power of two in 1..8192"};
    if (!(options.clamp_luminance >= 0) || !std::isfinite(options.clamp_luminance))
        return Error{diag::ExitCode::CommandLine, "BadClamp", "--clamp must be a positive luminance"};
    std::optional<ColorSpace> forced;
    if (!options.input_colorspace.empty()) {
        forced = color_space_by_name(options.input_colorspace);
        if (!forced)
            return Error{diag::ExitCode::CommandLine, "UnknownColorSpace",
                         "--input-colorspace '" + options.input_colorspace +
                             "' is not one of lin_rec709, acescg, aces2065-1, lin_rec2020, lin_p3d65, srgb"};
    }

    // While the file is read (its first part serial: reading, finding the scanlines), a task
    // computes the solid angles of the face sizes every build uses (the level sizes, all at or
    // below --size, and the source mips down from there; cube.h caches them, ~16 M instructions of
    // atan2 on the main thread before): it also starts TBB's worker threads before the first
    // parallel pass needs them. Waited for on every return (the results are only a cache).
    BackgroundTasks background;
    background.group.run([size = options.face_size] {
        for (std::uint32_t s = size; s >= 2; s /= 2) face_solid_angles_double(s);
    });

    // Load.
    Mark t;
    Image image;
    ColorSpace space = *color_space_by_name("lin_rec709");
    if (options.input) {
        auto loaded = load_image(*options.input);
        if (!loaded) return loaded.error();
        image = std::move(loaded->image);
        if (forced)
            space = *forced;
        else if (loaded->metadata_space)
            space = *loaded->metadata_space;
    } else {
        image = render_studio(options.studio_height, options.studio);
    }
    rep.width = image.width;
    rep.height = image.height;
    rep.colorspace = space.name;
    rep.stages.push_back({"load", seconds_since(t), cpu_since(t)});
    const std::optional<Layout> layout = detect_layout(image.width, image.height);
    if (!layout) return Error{diag::ExitCode::InvalidInput, "EmptyImage", "the image has no pixels"};
    rep.layout = std::string(layout_name(*layout));
    if (*layout == Layout::Equirect && image.width != 2 * image.height && !(image.width == 1 && image.height == 1))
        built.diagnostics.push_back({"NonStandardAspect", diag::Severity::Warning, who, "", std::nullopt,
                                     "a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                         " image is neither 2:1 nor a cube strip (6:1, 1:6) or cross (4:3, 3:4);"
                                         " it is read as an equirect stretched over the whole sphere"});

    // Sanitise first (NaN would poison the colour matrix), convert, sanitise what the matrix made
    // negative (out-of-gamut colours), clamp.
    t = Mark{};
    rep.sanitized = sanitize(image);
    auto conv = convert_to_working_space(image, space);
    if (!conv) return conv.error();
    // Only a conversion can have made channels negative again.
    const SanitizeCounts gamut = *conv ? sanitize(image) : SanitizeCounts{};
    rep.stages.push_back({"colorspace_sanitize", seconds_since(t), cpu_since(t)});
    if (rep.sanitized.total() > 0)
        built.diagnostics.push_back({"SanitizedTexels", diag::Severity::Warning, who, "", std::nullopt,
                                     std::to_string(rep.sanitized.total()) +
                                         " texels sanitised to 0: " + std::to_string(rep.sanitized.nan) +
                                         " with NaN, " + std::to_string(rep.sanitized.inf) + " with +-Inf, " +
                                         std::to_string(rep.sanitized.negative) + " with negative channels"});
    if (gamut.total() > 0)
        built.diagnostics.push_back({"OutOfGamut", diag::Severity::Warning, who, "", std::nullopt,
                                     std::to_string(gamut.total()) + " texels fell outside linear Rec.709 after the " +
                                         space.name + " conversion; their negative channels were set to 0"});
    if (options.clamp_luminance > 0) {
        rep.clamped = clamp_luminance(image, options.clamp_luminance);
        if (rep.clamped > 0)
            built.diagnostics.push_back({"ClampedTexels", diag::Severity::Warning, who, "", std::nullopt,
                                         std::to_string(rep.clamped) + " texels compressed to luminance " +
                                             format_g(options.clamp_luminance) + " (--clamp)"});
    }
    // The range ceiling: beyond 64 x 65504 no RGBA16F level can hold a texel's energy near it,
    // and float sums of kernel x radiance x solid angle would approach overflow.
    rep.range_compressed = clamp_luminance(image, kInputCeiling);
    if (rep.range_compressed > 0)
        built.diagnostics.push_back({"OutOfRange", diag::Severity::Warning, who, "", std::nullopt,
                                     std::to_string(rep.range_compressed) + " texels above luminance " +
                                         format_g(kInputCeiling) +
                                         " (64 x the RGBA16F maximum) were compressed to it, hue kept"});
    const float max_lum = max_luminance(image.rgb);

    // Cube.
    t = Mark{};
    CubeMap cube;
    double exact_energy = 0;  // equirect inputs with measure_energy: the input's own integral
    if (*layout == Layout::Equirect) {
        std::uint32_t src = options.face_size;
        while (src * 2 <= image.width / 4 && src < 2 * options.face_size) src *= 2;
        // A large equirect is box-reduced first (energy kept, projection.h): the cube's lookups
        // then cost at most what they cost for a 4k input, whatever the input's size.
        if (options.measure_energy) exact_energy = lum3(equirect_integral(image));
        std::optional<Image> reduced = reduce_equirect_for(image, src);
        // Freed as soon as nothing reads it (Options::keep_image): the cube and every later
        // buffer then reuse its memory (an 8k float equirect's is 400 MB) instead of fresh pages
        // the kernel must zero.
        if (reduced && !options.keep_image) image = Image{};
        cube = equirect_to_cube(reduced ? *reduced : image, src, quality.resample_density);
    } else {
        cube = layout_to_cube(image, *layout);
        if (!is_pow2(cube.size) || cube.size < options.face_size) cube = resample_cube(cube, options.face_size);
        while (cube.size > 2 * options.face_size) cube = downsample(cube);
    }
    if (!options.keep_image) image = Image{};
    rep.source_face_size = cube.size;
    rep.source_energy = lum3(cube_integral(cube));
    if (exact_energy > 0) rep.resample_energy_error = (rep.source_energy - exact_energy) / exact_energy;
    rep.stages.push_back({"cube", seconds_since(t), cpu_since(t)});

    t = Mark{};
    const std::vector<LevelPlan> plan = plan_levels(options.face_size, options.min_face_size, cube.size, quality);
    const bool sampled =
        std::any_of(plan.begin(), plan.end(), [](const LevelPlan& p) { return p.method == Method::Importance; });
    std::uint32_t largest_brute = 4;  // the centroids a plan reads (smaller ones are cluster sizes)
    for (const LevelPlan& p : plan) largest_brute = std::max(largest_brute, p.brute_source);
    auto source_ptr =
        std::make_shared<const PrefilterSource>(std::move(cube), quality.split_max, sampled, largest_brute);
    const PrefilterSource& source = *source_ptr;
    rep.stages.push_back({"source_mips", seconds_since(t), cpu_since(t)});

    venv::Environment& env = built.env;
    env.face_size = options.face_size;
    env.fast = options.fast;
    env.mapping = venv::RoughnessMapping::Linear;
    env.level_texels = venv::LevelTexels::CentreValue;
    env.dfg_geometry = venv::DfgGeometry::HeightCorrelatedSmith;
    rep.fast = options.fast;
    // Every level first (float), then one radiance scale for all that fits the brightest texel
    // under 65504 / 2 (venv 1.1), then RGBA16F.
    // The SH projection reads only the source's 64^2 mip: it runs beside the levels (it was ~8 M
    // instructions on the main thread alone after them), the same computation on one thread. So
    // does sizing every level's RGBA16F texels (std::vector zero-fills them: ~4 M instructions and
    // the first touch of ~4 MB, serial inside encode_level before).
    WindowedSh sh;
    StageTime sh_time;
    std::vector<std::vector<std::uint16_t>> texels(plan.size());
    BackgroundTasks beside_levels;  // after what the task uses: waited for before they go
    beside_levels.group.run([&] {
        const ThreadMark m;
        sh = sh_irradiance(source.mip(std::min(64u, source.mips().front().size)));
        sh_time = m.elapsed();
    });
    beside_levels.group.run([&] {
        for (std::size_t i = 0; i < plan.size(); ++i)
            texels[i].resize(std::size_t(kFaces) * plan[i].size * plan[i].size * 4);
    });
    std::vector<CubeMap> filtered;
    float max_channel = 0;
    for (const LevelPlan& p : plan) {
        t = Mark{};
        // A Copy level is the source mip itself: read in place, not copied (4.7 MB for 256^2).
        filtered.push_back(p.method == Method::Copy ? CubeMap{} : prefilter_level(source, p, quality));
        const CubeMap& made = p.method == Method::Copy ? source.mip(p.size) : filtered.back();
        max_channel = std::max(max_channel, max_value(made.rgb));
        LevelReport lr;
        lr.seconds = seconds_since(t);
        lr.cpu_seconds = cpu_since(t);
        lr.size = p.size;
        lr.roughness = p.roughness;
        lr.method = p.method;
        lr.samples = p.samples;
        lr.brute_source = p.brute_source;
        rep.levels.push_back(lr);
    }
    env.radiance_scale = radiance_scale_for(max_channel);
    rep.radiance_scale = env.radiance_scale;
    beside_levels.group.wait();
    std::uint64_t compressed_total = 0;
    for (std::size_t i = 0; i < plan.size(); ++i) {
        const LevelPlan& p = plan[i];
        LevelReport& lr = rep.levels[i];
        t = Mark{};
        venv::Level level;
        level.size = p.size;
        level.roughness = p.roughness;
        level.samples = p.method == Method::Importance ? p.samples : 0;
        level.texels = std::move(texels[i]);  // sized above: encode_level's resize keeps it
        lr.half_overflow = encode_level(p.method == Method::Copy ? source.mip(p.size) : filtered[i], env.radiance_scale,
                                        level.texels, max_channel);
        filtered[i] = CubeMap{};
        lr.seconds += seconds_since(t);
        lr.cpu_seconds += cpu_since(t);
        compressed_total += lr.half_overflow;
        if (options.measure_energy) {
            const double e = lum3(stored_integral(level, env.radiance_scale));
            lr.energy_error = rep.source_energy > 0 ? (e - rep.source_energy) / rep.source_energy : e;
        }
        rep.stages.push_back({"level_" + std::to_string(i), lr.seconds, lr.cpu_seconds});
        if (options.compare_reference) {
            const auto tr = Clock::now();
            const LevelReference ref = make_reference(source, p.size, p.roughness, options.reference_texels);
            const LevelError err = compare_to_reference(ref, decode_level(level, env.radiance_scale),
                                                        rep.source_energy / (4.0 * std::numbers::pi));
            lr.has_error = true;
            lr.rel_rmse = err.rel_rmse;
            lr.p999_stops = err.p999_stops;
            lr.texels_compared = err.texels_compared;
            lr.reference_source_size = ref.source_size;
            lr.reference_seconds = seconds_since(tr);
        }
        env.levels.push_back(std::move(level));
    }
    if (compressed_total > 0)
        built.diagnostics.push_back(
            {"HalfOverflow", diag::Severity::Warning, who, "", std::nullopt,
             std::to_string(compressed_total) +
                 " prefiltered texels exceeded 65504 (the RGBA16F maximum); their excess was spread"
                 " onto their neighbours"});

    // The solid-angle box mip keeps the integral exact; 64^2 is ample for band 2 (the task above;
    // its stage time is its own thread's; waited for before the encoding).
    env.sh = sh.sh;
    env.sh_window = sh.strength;
    env.sh_convention = venv::ShConvention::LambertRadiance;
    rep.sh_window = sh.strength;
    rep.stages.push_back({"sh", sh_time.seconds, sh_time.cpu_seconds});

    t = Mark{};
    env.dfg.size = kDfgSize;
    env.dfg.texels = stored_dfg_texels();  // integrated at build time (dfg.h)
    rep.stages.push_back({"dfg", seconds_since(t), cpu_since(t)});

    env.source.width = rep.width;
    env.source.height = rep.height;
    env.source.nan_count = saturate32(rep.sanitized.nan);
    env.source.inf_count = saturate32(rep.sanitized.inf);
    env.source.negative_count = saturate32(rep.sanitized.negative);
    env.source.max_luminance = std::isfinite(max_lum) ? max_lum : 0.0f;
    env.source.mean_luminance = float(rep.source_energy / (4.0 * std::numbers::pi));
    env.source.clamp_luminance = options.clamp_luminance;
    built.source = std::move(image);
    if (options.keep_source) built.prefilter_source = std::move(source_ptr);
    rep.total_seconds = seconds_since(start);
    rep.total_cpu_seconds = cpu_since(start);
    return built;
}

}  // namespace verve::ibl
