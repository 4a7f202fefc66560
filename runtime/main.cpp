// vpreview: render a verification preview of a .vmesh through headless OpenGL ES 3.0 (Mesa EGL).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "verve/cli.h"
#include "verve/diag/diagnostics.h"
#include "verve/runtime/preview.h"
#include "webgl2_backend.h"

namespace {

namespace rt = verve::runtime;

int fail(const rt::Error& e) {
    verve::diag::print(std::cerr, verve::diag::to_diagnostic(e, "vpreview"));
    return verve::diag::to_int(e.exit);
}

int run(int argc, char** argv) {
    CLI::App app{"vpreview: render a lit preview of a .vmesh on headless OpenGL ES 3.0 (Mesa EGL, surfaceless).",
                 "vpreview"};
    rt::PreviewOptions o;
    std::string model, env, ltc, output, camera = "auto", size = "512x512", morph, pick, fog, debug, backend = "egl";
    std::vector<std::string> lights;
    app.add_option("MODEL", model, "the .vmesh to render")->required();
    app.add_option("--env", env, "prefiltered environment (.venv); default: uniform radiance 0.5");
    app.add_option("--ltc", ltc, "LTC tables (ltc.bin), read only when a rect light is given");
    app.add_option("--camera", camera, "auto, or YAW,PITCH,DISTANCE (degrees, degrees, model units)");
    app.add_option("--size", size, "image size WxH (1..8192 each)");
    app.add_option("--light", lights,
                   "a light (repeatable; replaces the default key light; 'none' for IBL only): "
                   "dir:DX,DY,DZ,I | point:X,Y,Z,I[,RANGE] | spot:X,Y,Z,DX,DY,DZ,I,INNER,OUTER[,RANGE] | "
                   "rect:X,Y,Z,EXX,EXY,EXZ,EYX,EYY,EYZ,I, each optionally ,shadow (casts) and @R,G,B; "
                   "with no ,shadow anywhere the first dir and the first spot light cast")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--morph", morph,
                   "morph target weights w0,w1,... by record, or NAME=W,INDEX=W,... by target name or index "
                   "(missing: the targets' defaults)");
    app.add_option("--turntable", o.turntable, "write a contact sheet of N views around the model")
        ->check(CLI::Range(1u, 64u));
    app.add_option("--fog", fog,
                   "distance fog MODE,R,G,B,NEAR,FAR,DENSITY (MODE none|linear|exp|exp2 or 0..3; colour in "
                   "linear radiance; NEAR/FAR for linear, DENSITY for exp/exp2), or none");
    app.add_option("--debug", debug,
                   "write what the depth + normal prepass holds instead of the frame: depth | normals");
    app.add_flag("--stream", o.print_stream,
                 "print the shadow passes (SHADOW_PASS lines), then the draw-command stream, one command per line");
    app.add_option("--pick", pick, "print the name of the node under pixel X,Y (from the top left)");
    app.add_option("-o,--output", output, "the PNG to write");
    app.add_option("--backend", backend,
                   "egl: this runtime on OpenGL ES 3.0 (default); webgl2: the web library in headless Chromium "
                   "(docs/web.md), the same frame")
        ->check(CLI::IsMember({"egl", "webgl2"}));
    app.footer(verve::diag::kExitCodeHelp);
    const auto cli_exit = verve::cli::parse(app, argc, argv, [&] {
        if (output.empty() && !o.print_stream && pick.empty())
            throw CLI::ValidationError("-o", "nothing to do: give -o OUT.png, --stream or --pick");
    });
    if (cli_exit) return *cli_exit;
    o.model = model;
    if (!env.empty()) o.environment = env;
    if (!ltc.empty()) o.ltc = ltc;
    o.output = output;
    auto cam = rt::parse_camera(camera);
    if (!cam) return fail(cam.error());
    o.camera = *cam;
    auto wh = rt::parse_size(size);
    if (!wh) return fail(wh.error());
    o.width = wh->first;
    o.height = wh->second;
    if (!lights.empty()) {
        o.lights.emplace();
        for (const std::string& l : lights) {
            if (l == "none") continue;
            auto parsed = rt::parse_light(l);
            if (!parsed) return fail(parsed.error());
            o.lights->push_back(*parsed);
        }
    }
    if (!morph.empty() && morph.find('=') != std::string::npos) {
        // NAME=W or INDEX=W entries, comma-separated (a name may not contain ',' or '=').
        std::size_t start = 0;
        while (start <= morph.size()) {
            const std::size_t end = std::min(morph.find(',', start), morph.size());
            const std::string entry = morph.substr(start, end - start);
            const std::size_t eq = entry.rfind('=');
            const auto bad_entry = rt::make_error("BadOption", "--morph entry '" + entry + "' is not NAME=WEIGHT",
                                                  verve::diag::ExitCode::CommandLine);
            if (eq == std::string::npos || eq == 0) return fail(bad_entry);
            auto w = rt::parse_floats(entry.substr(eq + 1));
            if (!w || w->size() != 1) return fail(bad_entry);
            o.named_morph_weights.emplace_back(entry.substr(0, eq), (*w)[0]);
            start = end + 1;
        }
    } else if (!morph.empty()) {
        auto w = rt::parse_floats(morph);
        if (!w) return fail(w.error());
        o.morph_weights = *w;
    }
    if (!fog.empty()) {
        auto f = rt::parse_fog(fog);
        if (!f) return fail(f.error());
        o.fog = *f;
    }
    if (!debug.empty()) {
        auto d = rt::parse_debug_view(debug);
        if (!d) return fail(d.error());
        o.debug = *d;
    }
    if (!pick.empty()) {
        auto p = rt::parse_pixel(pick);
        if (!p) return fail(p.error());
        o.pick = *p;
    }
    if (backend == "webgl2") {
        auto rc = verve::vpreview::run_webgl2_preview(o);
        if (!rc) return fail(rc.error());
        return *rc;
    }
    auto report = rt::run_preview(o);
    if (!report) return fail(report.error());
    if (o.print_stream) std::cout << report->stream_text;
    if (o.pick) {
        if (report->picked)
            std::cout << "pick " << o.pick->first << "," << o.pick->second << ": node " << report->picked_node << " \""
                      << *report->picked << "\"\n";
        else
            std::cout << "pick " << o.pick->first << "," << o.pick->second << ": none\n";
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    return verve::cli::run_guarded("vpreview", [&] { return run(argc, argv); });
}
