// vpreview_bench: time per preview frame of one model, for scripts/bench/runtime (not a test).
//   vpreview_bench MODEL.vmesh [--env X.venv] [--size 512x512] [--frames 10]
// Prints one JSON object: the GL renderer, load, context + upload, first frame (shader
// compilation included) and the median / min / max of the following frames, in milliseconds.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <vector>

#include "verve/diag/exit_code.h"
#include "verve/runtime/preview.h"
#include "verve/runtime/renderer.h"

namespace rt = verve::runtime;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int fail(const rt::Error& e) {
    std::cerr << "vpreview_bench: error[" << e.code << "]: " << e.message << "\n";
    return verve::diag::to_int(e.exit);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vpreview_bench: time the preview frames of one model", "vpreview_bench"};
    std::string model, env, size = "512x512";
    unsigned frames = 10;
    app.add_option("MODEL", model, "the .vmesh")->required();
    app.add_option("--env", env, "a .venv (default: uniform radiance 0.5)");
    app.add_option("--size", size, "frame size WxH");
    app.add_option("--frames", frames, "timed frames after the first")->check(CLI::Range(1u, 1000u));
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
    const double load_ms = ms_since(t_load);

    const auto t_ctx = std::chrono::steady_clock::now();
    auto renderer = rt::Renderer::create(scene);
    if (!renderer) return fail(renderer.error());
    const double upload_ms = ms_since(t_ctx);

    rt::FrameOptions frame;
    frame.width = wh->first;
    frame.height = wh->second;
    frame.camera = rt::auto_camera(rt::scene_bounds(scene.mesh),
                                   static_cast<float>(frame.width) / static_cast<float>(frame.height));
    const auto t_first = std::chrono::steady_clock::now();
    auto first = (*renderer)->render(frame);
    if (!first) return fail(first.error());
    const double first_ms = ms_since(t_first);
    std::vector<double> times;
    for (unsigned i = 0; i < frames; ++i) {
        const auto t = std::chrono::steady_clock::now();
        auto img = (*renderer)->render(frame);
        if (!img) return fail(img.error());
        times.push_back(ms_since(t));
    }
    std::sort(times.begin(), times.end());
    const rt::FrameStats stats = (*renderer)->last_stats();
    std::cout << "{\"renderer\": \"" << (*renderer)->gl_renderer() << "\", \"width\": " << frame.width
              << ", \"height\": " << frame.height << ", \"draws\": " << stats.draws
              << ", \"programs\": " << stats.programs << ", \"load_ms\": " << load_ms
              << ", \"context_upload_ms\": " << upload_ms << ", \"first_frame_ms\": " << first_ms
              << ", \"median_ms\": " << times[times.size() / 2] << ", \"min_ms\": " << times.front()
              << ", \"max_ms\": " << times.back() << ", \"frames\": " << frames << "}\n";
    return 0;
}
