// gen_demo_hdr: prefilter an HDR/EXR environment (or the built-in studio) into a .venv.
// Only flag parsing lives here; everything else is verve::ibl::run_tool (tool.h).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "verve/cli.h"
#include "verve/diag/exit_code.h"
#include "verve/gen_demo_hdr/tool.h"
#include "verve/process_memory.h"

#ifndef VERVE_GL_IBL_FAST
#define VERVE_GL_IBL_FAST 0
#endif

int main(int argc, char** argv) {
    verve::prefer_huge_pages();  // before any thread: see process_memory.h
    CLI::App app{
        "gen_demo_hdr: prefilter an equirect (2:1) or cube (6:1, 1:6, 4:3, 3:4) HDR/EXR environment into a "
        ".venv\n"
        "(GGX specular mip chain in RGBA16F, 9-coefficient SH irradiance, split-sum DFG table).\n"
        "Without INPUT it uses the built-in procedural studio.",
        "gen_demo_hdr"};
    verve::ibl::ToolRequest req;
    std::string input, output, report, write_source;
    bool fast = VERVE_GL_IBL_FAST != 0, full = false;
    app.add_option("INPUT", input, "Radiance .hdr, OpenEXR or any image OpenImageIO reads");
    app.add_option("-o,--output", output, "the .venv to write (atomically)")->required();
    app.add_flag("--fast", fast,
                 VERVE_GL_IBL_FAST ? "fast IBL sample counts (the default of this GL_IBL_FAST build)"
                                   : "fast IBL sample counts: a markedly faster, coarser build");
    app.add_flag("--full", full, "full quality even in a GL_IBL_FAST build");
    app.add_option("--size", req.options.face_size, "level 0 face size, a power of two (default 256)")
        ->check(CLI::Range(1u, 8192u));
    app.add_option("--min-size", req.options.min_face_size,
                   "smallest face size of the chain, a power of two (default 16: bilinear lookups need it)")
        ->check(CLI::Range(1u, 8192u));
    app.add_option("--input-colorspace", req.options.input_colorspace,
                   "lin_rec709 (default unless the file says), acescg, aces2065-1, lin_rec2020, lin_p3d65, srgb");
    app.add_option("--clamp", req.options.clamp_luminance,
                   "compress texels above this luminance (hue kept); default: no clamping")
        // Not CLI::PositiveNumber: its message prints the range's end, DBL_MAX, in 309 digits.
        ->check(CLI::Validator(
            [](const std::string& text) {
                char* end = nullptr;
                const double v = std::strtod(text.c_str(), &end);
                const bool ok = end != text.c_str() && *end == '\0' && std::isfinite(v) && v > 0;
                return ok ? std::string() : text + " is not a positive number";
            },
            "POSITIVE"));
    app.add_option("--report", report, "write per-level error against a brute-force reference and stage times (JSON)");
    app.add_option("--write-source", write_source, "save the source image (e.g. the studio) as OpenEXR");
    app.add_flag("--sun", req.options.studio.sun, "built-in studio: add a sun of luminance ~5e4");
    app.add_flag("-q,--quiet", req.quiet, "no summary line");
    app.footer(verve::diag::kExitCodeHelp);
    const auto parsed = verve::cli::parse(app, argc, argv, [&] {
        if (fast && full && !VERVE_GL_IBL_FAST) throw CLI::ValidationError("--full", "cannot be combined with --fast");
    });
    if (parsed) return *parsed;
    if (!input.empty()) {
        req.options.input = input;
        req.options.input_display = input;
    }
    req.options.fast = fast && !full;
    req.output = output;
    req.options.measure_energy = !report.empty();  // only the report shows them
    if (!report.empty()) {
        req.report = report;
        req.options.compare_reference = true;
    }
    if (!write_source.empty()) req.write_source = write_source;
    return verve::cli::run_guarded("gen_demo_hdr", [&] { return verve::ibl::run_tool(req, std::cout, std::cerr); });
}
