// gen_demo_hdr_bench: error against run time for scripts/bench/ibl. For one input it builds the
// brute-force reference of every level once, then runs build_environment for the full and fast
// sample-count families at several sample scales and prints one CSV row per (config, level)
// plus a `total` row per config, and a `floor` row per level: the error of the reference itself
// once rounded to RGBA16F (the quantisation floor no prefilter can beat).
//
//   gen_demo_hdr_bench INPUT|studio [--size N] [--scales 0.25,0.5,1,2] [--repeat R] [--no-error]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>

#include "verve/formats/half.h"
#include "verve/gen_demo_hdr/pipeline.h"
#include "verve/gen_demo_hdr/reference.h"

using namespace verve::ibl;

namespace {

Quality scaled(Quality q, double s) {
    q.level1_samples = std::max(4u, std::uint32_t(std::lround(q.level1_samples * s)));
    q.max_samples = std::max(4u, std::uint32_t(std::lround(q.max_samples * s)));
    return q;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"gen_demo_hdr_bench: error against time per level, as CSV", "gen_demo_hdr_bench"};
    std::string input;
    std::uint32_t size = 256, repeat = 1, ref_texels = 1024;
    std::string scales_text = "0.25,0.5,1,2";
    bool no_error = false;
    float lod_bias = -100;
    std::uint32_t brute_max = 0, level1 = 0, max_samples = 0, split_max = 0, split_grid = 0,
                  footprint_grid = 0;
    std::string modes = "full,fast";
    app.add_option("INPUT", input, "an HDR/EXR file or 'studio'")->required();
    app.add_option("--size", size, "face size");
    app.add_option("--scales", scales_text, "sample-count multipliers");
    app.add_option("--repeat", repeat, "runs per config; the fastest time is kept");
    app.add_option("--reference-texels", ref_texels, "texels per level compared");
    app.add_flag("--no-error", no_error, "times only (no reference)");
    app.add_option("--lod-bias", lod_bias, "override the lod bias");
    app.add_option("--brute-max", brute_max, "override brute_max_size");
    app.add_option("--level1", level1, "override level1_samples (before scaling)");
    app.add_option("--max-samples", max_samples, "override max_samples (before scaling)");
    app.add_option("--modes", modes, "full,fast");
    app.add_option("--split-max", split_max, "override split_max");
    app.add_option("--split-grid", split_grid, "override split_grid");
    app.add_option("--footprint-grid", footprint_grid, "override footprint_grid");
    CLI11_PARSE(app, argc, argv);
    std::vector<double> scales;
    std::stringstream ss(scales_text);
    for (std::string item; std::getline(ss, item, ',');) scales.push_back(std::stod(item));

    Options base;
    base.face_size = size;
    if (input != "studio") base.input = input, base.input_display = input;
    base.keep_source = true;
    auto first = build_environment(base);
    if (!first) {
        std::cerr << first.error().message << "\n";
        return 1;
    }
    const PrefilterSource& source = *first->prefilter_source;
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
                    q.rgb[refs.back().texels[i] * 3 + std::size_t(c)] = verve::fmt::half_to_float(
                        verve::fmt::float_to_half(refs.back().values[i][std::size_t(c)]));
            const LevelError e = compare_to_reference(refs.back(), q, mean);
            std::cout << "floor,,," << refs.size() - 1 << "," << l.size << "," << l.roughness
                      << ",reference,0," << secs << ",," << e.rel_rmse << "," << e.p999_stops << ",0\n";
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
            if (brute_max) q.brute_max_size = brute_max;
            if (level1) q.level1_samples = level1;
            if (max_samples) q.max_samples = max_samples;
            if (split_max) q.split_max = split_max;
            if (split_grid) q.split_grid = split_grid;
            if (footprint_grid) q.footprint_grid = footprint_grid;
            o.quality = scaled(q, s);
            std::optional<Built> best;
            for (std::uint32_t r = 0; r < repeat; ++r) {  // keep the run of least CPU time
                auto b = build_environment(o);
                if (!b) return 4;
                if (!best || b->report.total_cpu_seconds < best->report.total_cpu_seconds)
                    best = std::move(b.value());
            }
            const char* mode = fast ? "fast" : "full";
            for (std::size_t i = 0; i < best->report.levels.size(); ++i) {
                const LevelReport& l = best->report.levels[i];
                LevelError e;
                if (!no_error) e = compare_to_reference(refs[i], decode_level(best->env.levels[i]), mean);
                std::cout << "level," << mode << "," << s << "," << i << "," << l.size << "," << l.roughness
                          << "," << method_name(l.method) << "," << l.samples << "," << l.seconds << ","
                          << l.cpu_seconds << "," << e.rel_rmse << "," << e.p999_stops << ","
                          << l.energy_error << "\n";
            }
            std::cout << "total," << mode << "," << s << ",,,,,," << best->report.total_seconds << ","
                      << best->report.total_cpu_seconds << ",,,\n";
        }
    return 0;
}
