// vpreview_bench: time per preview frame of one model, for scripts/bench/runtime (not a test).
//   vpreview_bench MODEL.vmesh [--env X.venv] [--ltc ltc.bin] [--size 512x512] [--frames 10]
//                  [--camera auto|YAW,PITCH,DISTANCE] [--light L]... [--fog F] [--debug depth|normals]
//                  [--shadow-map N] [--cascades N]   (values as vpreview's)
// Prints one JSON object: the GL renderer, load, context + upload, first frame (shader
// compilation included) and the median / min / max of the following frames, in milliseconds,
// and the GPU bytes the scene upload holds (renderer.h: GpuBytes).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <vector>

#include "verve/diag/diagnostics.h"
#include "verve/runtime/preview.h"
#include "verve/runtime/renderer.h"

namespace rt = verve::runtime;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int fail(const rt::Error& e) {
    verve::diag::print(std::cerr, verve::diag::to_diagnostic(e, "vpreview_bench"));
    return verve::diag::to_int(e.exit);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vpreview_bench: time the preview frames of one model", "vpreview_bench"};
    std::string model, env, ltc, size = "512x512", camera = "auto", fog, debug;
    std::vector<std::string> lights;
    unsigned frames = 10, shadow_map = 1024;
    int cascades = rt::kMaxCascades;
    app.add_option("MODEL", model, "the .vmesh")->required();
    app.add_option("--env", env, "a .venv (default: uniform radiance 0.5)");
    app.add_option("--size", size, "frame size WxH");
    app.add_option("--frames", frames, "timed frames after the first")->check(CLI::Range(1u, 1000u));
    app.add_option("--ltc", ltc, "LTC tables (for a rect light)");
    app.add_option("--camera", camera, "auto or YAW,PITCH,DISTANCE");
    app.add_option("--light", lights, "a light as vpreview's --light (repeatable)")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--fog", fog, "fog as vpreview's --fog");
    app.add_option("--debug", debug, "depth or normals: time the prepass frame");
    app.add_option("--shadow-map", shadow_map, "depth atlas tile size")->check(CLI::Range(16u, 4096u));
    app.add_option("--cascades", cascades, "at most this many cascades")->check(CLI::Range(1, rt::kMaxCascades));
    CLI11_PARSE(app, argc, argv);
    auto wh = rt::parse_size(size);
    if (!wh) return fail(wh.error());

    const auto t_load = std::chrono::steady_clock::now();
    rt::Scene scene;
    auto mesh = rt::load_mesh(model);
    if (!mesh) return fail(mesh.error());
    scene.mesh = std::move(*mesh);
    if (!env.empty()) {
        auto e = rt::load_environment(env);
        if (!e) return fail(e.error());
        scene.environment = std::move(*e);
    } else {
        scene.environment = rt::constant_environment(0.5f);
    }
    if (!ltc.empty()) {
        auto t = rt::load_ltc(ltc);
        if (!t) return fail(t.error());
        scene.ltc = std::move(*t);
    }
    const double load_ms = ms_since(t_load);

    const auto t_ctx = std::chrono::steady_clock::now();
    auto renderer = rt::Renderer::create(scene);
    if (!renderer) return fail(renderer.error());
    const double upload_ms = ms_since(t_ctx);

    rt::FrameOptions frame;
    frame.width = wh->first;
    frame.height = wh->second;
    const float aspect = static_cast<float>(frame.width) / static_cast<float>(frame.height);
    auto cam = rt::parse_camera(camera);
    if (!cam) return fail(cam.error());
    frame.camera = rt::auto_camera(rt::scene_bounds(scene.mesh), aspect);
    if (*cam) {  // as vpreview: an orbit around the bounds' centre, clip planes fitted
        const rt::Vec3 target = frame.camera.target;
        frame.camera = **cam;
        frame.camera.target = target;
        frame.camera = rt::fit_clip_planes(frame.camera, scene.mesh, aspect);
    }
    if (!lights.empty()) frame.lights.clear();
    for (const std::string& l : lights) {
        if (l == "none") continue;
        auto parsed = rt::parse_light(l);
        if (!parsed) return fail(parsed.error());
        frame.lights.push_back(*parsed);
    }
    if (!fog.empty()) {
        auto f = rt::parse_fog(fog);
        if (!f) return fail(f.error());
        frame.fog = *f;
    }
    if (!debug.empty()) {
        auto d = rt::parse_debug_view(debug);
        if (!d) return fail(d.error());
        frame.debug = *d;
    }
    frame.shadow_map_size = shadow_map;
    frame.max_cascades = cascades;
    const auto t_first = std::chrono::steady_clock::now();
    auto first = (*renderer)->render(frame);
    if (!first) return fail(first.error());
    const double first_ms = ms_since(t_first);
    std::vector<double> times, cpu;  // wall; process CPU (every llvmpipe thread), less noisy
    for (unsigned i = 0; i < frames; ++i) {
        const auto t = std::chrono::steady_clock::now();
        const std::clock_t c = std::clock();
        auto img = (*renderer)->render(frame);
        if (!img) return fail(img.error());
        cpu.push_back(1000.0 * static_cast<double>(std::clock() - c) / CLOCKS_PER_SEC);
        times.push_back(ms_since(t));
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    const rt::FrameStats stats = (*renderer)->last_stats();
    const rt::GpuBytes gpu = (*renderer)->gpu_bytes();
    std::cout << "{\"renderer\": \"" << (*renderer)->gl_renderer() << "\", \"width\": " << frame.width
              << ", \"height\": " << frame.height << ", \"draws\": " << stats.draws
              << ", \"programs\": " << stats.programs << ", \"shadow_passes\": " << stats.shadow_passes
              << ", \"shadow_draws\": " << stats.shadow_draws << ", \"load_ms\": " << load_ms
              << ", \"context_upload_ms\": " << upload_ms << ", \"first_frame_ms\": " << first_ms
              << ", \"median_ms\": " << times[times.size() / 2] << ", \"median_cpu_ms\": " << cpu[cpu.size() / 2]
              << ", \"min_ms\": " << times.front() << ", \"max_ms\": " << times.back() << ", \"frames\": " << frames
              << ", \"gpu_bytes\": {\"vertex\": " << gpu.vertex << ", \"index\": " << gpu.index
              << ", \"textures\": " << gpu.textures << ", \"morph_atlas\": " << gpu.morph_atlas
              << ", \"instances\": " << gpu.instances << ", \"total\": " << gpu.total() << "}}\n";
    return 0;
}
