// gen_demo_hdr_bench: error against run time for scripts/bench/ibl. For one input it builds the
// brute-force reference of every level once, then runs build_environment for the full and fast
// quality families at several scales (Brute's texels per lobe width and near radius, Importance's
// sample counts, times the scale) and prints one CSV row per (config, level)
// plus a `total` row per config, and a `floor` row per level: the error of the reference itself
// once rounded to RGBA16F (the quantisation floor no prefilter can beat).
//
//   gen_demo_hdr_bench INPUT|studio [--size N] [--scales 0.25,0.5,1,2] [--repeat R] [--no-error]
//   gen_demo_hdr_bench INPUT|studio --bilinear 1,2,4,8,16,32   (the smallest face size, docs/ibl.md)
//   gen_demo_hdr_bench --stress CORPUS_DIR [--size N] [--only NAME]   (the stress table of docs/ibl.md)
//   gen_demo_hdr_bench --stress CORPUS_DIR --write-inputs DIR [--only NAME]   (its synthetic inputs)
//
// --stress runs the full and the fast quality with the reference on every file of CORPUS_DIR and
// on synthetic inputs (suns of 1e3..1e6 on a face centre, an edge, a corner and the pole; 1x1,
// 64x32, all-black, constant, 8k), one CSV row each: worst level relative RMSE, worst 99.9th
// percentile error in stops, worst |energy error|, finite, warnings, and the CPU and wall time
// of each mode without the reference (the least CPU of three runs).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "verve/formats/half.h"
#include "verve/formats/venv.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/pipeline.h"
#include "verve/gen_demo_hdr/projection.h"
#include "verve/gen_demo_hdr/reference.h"
#include "verve/process_memory.h"

using namespace verve::ibl;

namespace {

// Scale s of a quality: Brute's source resolution (texels per lobe width) and near radius, and
// Importance's sample counts, times s.
Quality scaled(Quality q, double s) {
    q.brute_texels_per_fwhm = float(q.brute_texels_per_fwhm * s);
    q.near_fwhm = float(q.near_fwhm * s);
    q.level1_samples = std::max(4u, std::uint32_t(std::lround(q.level1_samples * s)));
    q.max_samples = std::max(4u, std::uint32_t(std::lround(q.max_samples * s)));
    return q;
}

// The error of bilinear lookups between texel centres: `count` fixed quasi-random directions
// (a Fibonacci sphere), each level read with the seamless bilinear sampler as a GPU reads it,
// against the reference integral there. One CSV row per level.
void bilinear_rows(const std::string& label, const Built& b, const PrefilterSource& source, std::size_t count) {
    std::vector<Vec3> dirs(count);
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < count; ++i) {
        const double y = 1.0 - 2.0 * (double(i) + 0.5) / double(count), r = std::sqrt(1.0 - y * y);
        dirs[i] = {float(r * std::cos(golden * double(i))), float(y), float(r * std::sin(golden * double(i)))};
    }
    for (std::size_t i = 0; i < b.env.levels.size(); ++i) {
        const auto& level = b.env.levels[i];
        const CubeSampler sampler(std::vector<CubeMap>{decode_level(level, b.env.radiance_scale)});
        // The rough levels only (r >= 1/2, where a face can be too small for its lobe), against the
        // reference over the 128^2 source mip (at least 13 texels per lobe width there).
        if (level.roughness < 0.5f) continue;
        const std::uint32_t q = std::min(128u, source.mips().front().size);
        const std::vector<Vec3> ref = reference_values(source.mip(q), level.roughness, dirs);
        double num = 0, den = 0;
        for (std::size_t k = 0; k < count && !ref.empty(); ++k) {
            const Vec3 v = sampler.bilinear(dirs[k], 0);
            const double y = luminance(v[0], v[1], v[2]), yr = luminance(ref[k][0], ref[k][1], ref[k][2]);
            num += (y - yr) * (y - yr), den += yr * yr;
        }
        std::cout << "bilinear," << label << ",," << i << "," << level.size << "," << level.roughness << ",,,,,"
                  << (den > 0 ? std::sqrt(num / den) : 0.0) << ",,\n";
    }
}

// A sun (0.53 degree disc of luminance `lum`) toward `dir` on a dim sky, as a w x w/2 equirect.
Image sun_image(std::uint32_t w, const Vec3& dir, float lum) {
    Image im(w, w / 2);
    const double len = std::sqrt(double(dir[0]) * dir[0] + double(dir[1]) * dir[1] + double(dir[2]) * dir[2]);
    const double cos_r = std::cos(0.265 * std::numbers::pi / 180.0);
    for (std::uint32_t y = 0; y < im.height; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            double acc = 0;
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    const Vec3 d = equirect_direction((float(x) + (float(i) + 0.5f) / 4) / float(w),
                                                      (float(y) + (float(j) + 0.5f) / 4) / float(im.height));
                    const double c = (d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2]) / len;
                    acc += c > cos_r ? lum : 0.0;
                }
            const Vec3 d = equirect_direction((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(im.height));
            const float sky = 0.05f + 0.2f * std::max(0.0f, d[1]);
            float* p = &im.rgb[(std::size_t(y) * w + x) * 3];
            p[0] = p[1] = p[2] = float(acc / 16) + sky;
        }
    return im;
}

// `write_to` non-empty: only writes the synthetic inputs there (float OpenEXR, as the table reads
// them) and returns, for timing the command on them.
int stress(const std::string& corpus, std::uint32_t size, const std::string& only, const std::string& write_to) {
    namespace fs = std::filesystem;
    std::vector<std::pair<std::string, fs::path>> inputs;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(corpus)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
        if (f.filename().string().find(only) != std::string::npos) inputs.emplace_back(f.filename().string(), f);
    const fs::path tmp = write_to.empty() ? fs::temp_directory_path() / "gen_demo_hdr_stress" : fs::path(write_to);
    fs::create_directories(tmp);
    auto add = [&](const std::string& name, const Image& im) {
        if (name.find(only) == std::string::npos) return;  // not asked for: not even written
        const fs::path p = tmp / (name + ".exr");
        if (!save_image(p, im).ok()) return;
        inputs.emplace_back(name, p);
    };
    const float r2 = float(1 / std::sqrt(2.0)), r3 = float(1 / std::sqrt(3.0));
    for (const float lum : {1e3f, 1e4f, 1e5f, 1e6f}) {
        const std::string l = std::to_string(int(std::log10(lum)));
        add("sun_1e" + l + "_face_centre", sun_image(1024, {0, 0, -1}, lum));
        add("sun_1e" + l + "_edge", sun_image(1024, {r2, 0, -r2}, lum));
        add("sun_1e" + l + "_corner", sun_image(1024, {r3, r3, -r3}, lum));
        add("sun_1e" + l + "_pole", sun_image(1024, {0, 1, 0}, lum));
    }
    Image one(1, 1);
    one.rgb = {1.0f, 0.5f, 0.25f};
    add("1x1", one);
    Image small(64, 32);
    for (std::uint32_t y = 0; y < 32; ++y)
        for (std::uint32_t x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                small.rgb[(std::size_t(y) * 64 + x) * 3 + std::size_t(c)] = float(x + y * c) / 32.0f;
    add("64x32_gradient", small);
    add("all_black", Image(1024, 512));
    Image flat(1024, 512);
    for (float& v : flat.rgb) v = 2.0f;
    add("constant_2", flat);
    add("8k_sun_1e5", sun_image(8192, {0.3f, 0.5f, -0.81f}, 1e5f));
    if (!write_to.empty()) return 0;
    std::cout << "input,width,height,level0_rel_rmse,worst_rel_rmse_levels_1_up,worst_level,worst_p999_stops,"
                 "worst_abs_energy_error,finite,warnings,fast_worst_rel_rmse,fast_worst_level,"
                 "fast_worst_abs_energy_error,full_cpu_seconds,fast_cpu_seconds,full_seconds,fast_seconds\n";
    for (const auto& [name, path] : inputs) {
        Options o;
        o.input = path;
        o.input_display = name;
        o.face_size = size;
        o.keep_source = true;
        auto b = build_environment(o);
        if (!b) {
            std::cout << name << ",,,,,,error," << b.error().code << ",\n";
            continue;
        }
        Options of = o;
        of.fast = true;
        of.keep_source = false;
        auto bf = build_environment(of);
        if (!bf) return 4;
        // Both modes against the reference from full's source cube (fast resamples a smaller one):
        // 512 texels per level, as docs/ibl.md's table.
        const double mean = b->report.source_energy / (4.0 * std::numbers::pi);
        for (std::size_t i = 0; i < b->env.levels.size(); ++i) {
            const auto& level = b->env.levels[i];
            const LevelReference ref = make_reference(*b->prefilter_source, level.size, level.roughness, 512);
            for (Built* built : {&*b, &*bf}) {
                const LevelError e =
                    compare_to_reference(ref, decode_level(built->env.levels[i], built->env.radiance_scale), mean);
                built->report.levels[i].rel_rmse = e.rel_rmse;
                built->report.levels[i].p999_stops = e.p999_stops;
            }
            // Fast's energy against full's source too (its own source's resampling included).
            LevelReport& lf = bf->report.levels[i];
            if (b->report.source_energy > 0)
                lf.energy_error = (1.0 + lf.energy_error) * bf->report.source_energy / b->report.source_energy - 1.0;
        }
        // Times without the reference: the least CPU time of three runs of each mode.
        auto timed = [&](bool fast) {
            Options t = o;
            t.fast = fast;
            t.keep_source = false;
            std::pair<double, double> best{1e30, 1e30};  // cpu, wall
            for (int r = 0; r < 3; ++r) {
                auto run = build_environment(t);
                if (run && run->report.total_cpu_seconds < best.first)
                    best = {run->report.total_cpu_seconds, run->report.total_seconds};
            }
            return best;
        };
        const auto full_time = timed(false), fast_time = timed(true);
        struct Worst {
            double rmse = 0, stops = 0, energy = 0;
            std::size_t level = 0;
        };
        auto worst_of = [](const Report& r) {
            Worst w;
            for (std::size_t i = 0; i < r.levels.size(); ++i) {
                const LevelReport& l = r.levels[i];
                if (i > 0 && l.rel_rmse > w.rmse) w.rmse = l.rel_rmse, w.level = i;
                w.stops = std::max(w.stops, l.p999_stops);
                w.energy = std::max(w.energy, std::fabs(l.energy_error));
            }
            return w;
        };
        const Worst full = worst_of(b->report), fast = worst_of(bf->report);
        const double rmse0 = b->report.levels.empty() ? 0.0 : b->report.levels[0].rel_rmse;
        const bool finite = verve::venv::validate(b->env).ok() && verve::venv::validate(bf->env).ok();
        std::string warnings;
        for (const auto& d : b->diagnostics) warnings += (warnings.empty() ? "" : " ") + d.code;
        std::cout << name << "," << b->report.width << "," << b->report.height << "," << rmse0 << "," << full.rmse
                  << "," << full.level << "," << full.stops << "," << full.energy << "," << (finite ? "yes" : "no")
                  << "," << warnings << "," << fast.rmse << "," << fast.level << "," << fast.energy << ","
                  << full_time.first << "," << fast_time.first << "," << full_time.second << "," << fast_time.second
                  << "\n";
        if (path.parent_path() == tmp) fs::remove(path);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    verve::prefer_huge_pages();  // before any thread: see process_memory.h
    CLI::App app{"gen_demo_hdr_bench: error against time per level, as CSV", "gen_demo_hdr_bench"};
    std::string input;
    std::uint32_t size = 256, repeat = 1, ref_texels = 1024;
    std::string scales_text = "0.25,0.5,1,2";
    bool no_error = false;
    float lod_bias = -100, texels_per_fwhm = 0, near_fwhm = 0, near_clusters = 0;
    std::uint32_t cluster_ratio = 0, cluster_min = 0, half_above = 0;
    std::uint32_t brute_max = 0, level1 = 0, max_samples = 0, split_max = 0, min_size = kDefaultMinFaceSize;
    std::string bilinear_sizes;
    std::string modes = "full,fast";
    std::string stress_dir, stress_only, write_inputs;
    app.add_option("INPUT", input, "an HDR/EXR file or 'studio'");
    app.add_option("--stress", stress_dir, "the stress table over this corpus directory and synthetic inputs");
    app.add_option("--write-inputs", write_inputs,
                   "--stress: only write the synthetic inputs (float OpenEXR) into this directory");
    app.add_option("--only", stress_only, "--stress: only the inputs whose name contains this");
    app.add_option("--size", size, "face size");
    app.add_option("--scales", scales_text, "sample-count multipliers");
    app.add_option("--repeat", repeat, "runs per config; the fastest time is kept");
    app.add_option("--reference-texels", ref_texels, "texels per level compared");
    app.add_flag("--no-error", no_error, "times only (no reference)");
    app.add_option("--lod-bias", lod_bias, "override the lod bias");
    app.add_option("--brute-max", brute_max, "override brute_max_source");
    app.add_option("--texels-per-fwhm", texels_per_fwhm, "override brute_texels_per_fwhm (before scaling)");
    app.add_option("--near-fwhm", near_fwhm, "override near_fwhm (before scaling)");
    app.add_option("--near-clusters", near_clusters, "override near_clusters");
    app.add_option("--cluster-ratio", cluster_ratio, "override cluster_ratio");
    app.add_option("--cluster-min", cluster_min, "override cluster_min_source");
    app.add_option("--half-above", half_above, "override half_resolution_above");
    app.add_option("--min-size", min_size, "the chain's smallest face size");
    app.add_option("--bilinear", bilinear_sizes,
                   "only: bilinear-lookup error of every level for these smallest face sizes (e.g. 1,2,4,8,16,32)");
    app.add_option("--level1", level1, "override level1_samples (before scaling)");
    app.add_option("--max-samples", max_samples, "override max_samples (before scaling)");
    app.add_option("--modes", modes, "full,fast");
    app.add_option("--split-max", split_max, "override split_max");
    CLI11_PARSE(app, argc, argv);
    if (!stress_dir.empty()) return stress(stress_dir, size, stress_only, write_inputs);
    if (input.empty()) {
        std::cerr << "gen_demo_hdr_bench: INPUT or --stress DIR is required\n";
        return 2;
    }
    std::vector<double> scales;
    std::stringstream ss(scales_text);
    for (std::string item; std::getline(ss, item, ',');) scales.push_back(std::stod(item));

    Options base;
    base.face_size = size;
    base.min_face_size = min_size;
    if (input != "studio") base.input = input, base.input_display = input;
    base.keep_source = true;
    auto first = build_environment(base);
    if (!first) {
        std::cerr << first.error().message << "\n";
        return 1;
    }
    const PrefilterSource& source = *first->prefilter_source;
    if (!bilinear_sizes.empty()) {
        std::cout << "kind,mode,scale,level,size,roughness,method,samples,seconds,cpu_seconds,rel_rmse,p999_"
                     "stops,energy_error\n";
        std::stringstream bs(bilinear_sizes);
        for (std::string item; std::getline(bs, item, ',');) {
            Options o = base;
            o.keep_source = false;
            o.min_face_size = std::uint32_t(std::stoul(item));
            auto b = build_environment(o);
            if (!b) return 4;
            bilinear_rows("min" + item, *b, source, 1024);
        }
        return 0;
    }
    const double mean = first->report.source_energy / (4.0 * std::numbers::pi);
    std::vector<LevelReference> refs;
    std::cout << "kind,mode,scale,level,size,roughness,method,samples,seconds,cpu_seconds,rel_rmse,p999_"
                 "stops,energy_error\n";
    if (!no_error) {
        for (const LevelReport& l : first->report.levels) {
            const auto t = std::chrono::steady_clock::now();
            refs.push_back(make_reference(source, l.size, l.roughness, ref_texels));
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
            // The floor: the reference rounded to RGBA16F.
            CubeMap q(l.size);
            for (std::size_t i = 0; i < refs.back().texels.size(); ++i)
                for (int c = 0; c < 3; ++c)
                    q.rgb[refs.back().texels[i] * 3 + std::size_t(c)] =
                        verve::fmt::half_to_float(verve::fmt::float_to_half(refs.back().values[i][std::size_t(c)]));
            const LevelError e = compare_to_reference(refs.back(), q, mean);
            std::cout << "floor,,," << refs.size() - 1 << "," << l.size << "," << l.roughness << ",reference,0," << secs
                      << ",," << e.rel_rmse << "," << e.p999_stops << ",0\n";
        }
    }
    for (const bool fast : {false, true})
        for (const double s : scales) {
            if (modes.find(fast ? "fast" : "full") == std::string::npos) continue;
            Options o = base;
            o.keep_source = false;
            o.fast = fast;
            Quality q = fast ? fast_quality() : full_quality();
            if (lod_bias > -100) q.lod_bias = lod_bias;
            if (brute_max) q.brute_max_source = brute_max;
            if (texels_per_fwhm > 0) q.brute_texels_per_fwhm = texels_per_fwhm;
            if (near_fwhm > 0) q.near_fwhm = near_fwhm;
            if (near_clusters > 0) q.near_clusters = near_clusters;
            if (cluster_ratio) q.cluster_ratio = cluster_ratio;
            if (cluster_min) q.cluster_min_source = cluster_min;
            if (half_above) q.half_resolution_above = half_above;
            if (level1) q.level1_samples = level1;
            if (max_samples) q.max_samples = max_samples;
            if (split_max) q.split_max = split_max;
            o.quality = scaled(q, s);
            std::optional<Built> best;
            for (std::uint32_t r = 0; r < repeat; ++r) {  // keep the run of least CPU time
                auto b = build_environment(o);
                if (!b) return 4;
                if (!best || b->report.total_cpu_seconds < best->report.total_cpu_seconds) best = std::move(b.value());
            }
            const char* mode = fast ? "fast" : "full";
            for (std::size_t i = 0; i < best->report.levels.size(); ++i) {
                const LevelReport& l = best->report.levels[i];
                LevelError e;
                if (!no_error)
                    e = compare_to_reference(refs[i], decode_level(best->env.levels[i], best->env.radiance_scale),
                                             mean);
                std::cout << "level," << mode << "," << s << "," << i << "," << l.size << "," << l.roughness << ","
                          << method_name(l.method) << "," << l.samples << "," << l.seconds << "," << l.cpu_seconds
                          << "," << e.rel_rmse << "," << e.p999_stops << "," << l.energy_error << "\n";
            }
            std::cout << "total," << mode << "," << s << ",,,,,," << best->report.total_seconds << ","
                      << best->report.total_cpu_seconds << ",,,\n";
        }
    return 0;
}
