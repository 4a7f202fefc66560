// vpreview's library function: load, render (one view or a turntable contact sheet), write the
// PNG, optionally print the stream or pick a node. The tool's main only parses the command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "verve/runtime/camera.h"
#include "verve/runtime/error.h"
#include "verve/runtime/fog.h"
#include "verve/runtime/lights.h"
#include "verve/runtime/renderer.h"

namespace verve::runtime {

struct PreviewOptions {
    std::filesystem::path model;                       // .vmesh, required
    std::optional<std::filesystem::path> environment;  // .venv; none: constant radiance 0.5
    std::optional<std::filesystem::path> ltc;          // ltc.bin; read only when a rect light is present
    std::filesystem::path output;                      // .png; empty: render nothing to disk
    std::optional<Camera> camera;                      // none: auto framing
    std::uint32_t width = 512, height = 512;
    std::optional<std::vector<Light>> lights;  // none: default_lights()
    std::vector<float> morph_weights;
    // --morph NAME=W,...: weights by target name or record index (morph.h, named_morph_weights);
    // used instead of morph_weights when not empty.
    std::vector<std::pair<std::string, float>> named_morph_weights;
    std::uint32_t turntable = 0;        // > 0: a contact sheet of N views
    Fog fog;                            // --fog
    DebugView debug = DebugView::None;  // --debug depth|normals: the prepass instead of the frame
    bool print_stream = false;
    std::optional<std::pair<std::uint32_t, std::uint32_t>> pick;
};

struct PreviewReport {
    std::string stream_text;            // with print_stream
    std::optional<std::string> picked;  // with pick: the node's name ("" unnamed), nullopt: none
    int picked_node = -1;
    std::string gl_renderer;
};

Result<PreviewReport> run_preview(const PreviewOptions& options);

// BadOption when --turntable's contact sheet would exceed 16384 pixels a side (the PNG writer's
// limit); both backends refuse it before rendering a frame.
std::optional<Error> check_contact_sheet(const PreviewOptions& options);

// Command-line values. Errors: BadOption with what was expected.
//   "auto" -> nullopt; "YAW,PITCH,DISTANCE" in degrees, degrees, model units (distance > 0)
Result<std::optional<Camera>> parse_camera(std::string_view text);
//   "WxH", each 1..8192
Result<std::pair<std::uint32_t, std::uint32_t>> parse_size(std::string_view text);
//   "w0,w1,..." finite floats
Result<std::vector<float>> parse_floats(std::string_view text);
//   "depth" | "normals" | "none"
Result<DebugView> parse_debug_view(std::string_view text);
//   "X,Y" non-negative integers
Result<std::pair<std::uint32_t, std::uint32_t>> parse_pixel(std::string_view text);

}  // namespace verve::runtime
