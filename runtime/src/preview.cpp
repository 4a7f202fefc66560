#include "verve/runtime/preview.h"

#include <charconv>
#include <cmath>

#include "parse_numbers.h"
#include "verve/formats/texture_codec.h"
#include "verve/runtime/morph.h"
#include "verve/runtime/renderer.h"
#include "verve/runtime/scene.h"

namespace verve::runtime {

namespace {

Error bad(std::string what) {
    return make_error("BadOption", std::move(what), diag::ExitCode::CommandLine);
}

std::optional<std::uint32_t> parse_uint(std::string_view s) {
    std::uint32_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

Result<std::pair<std::uint32_t, std::uint32_t>> parse_pair(std::string_view text, char sep, const char* what) {
    const std::size_t at = text.find(sep);
    if (at == std::string_view::npos)
        return bad(std::string(what) + ": expected two integers separated by '" + sep + "'");
    const auto a = parse_uint(text.substr(0, at)), b = parse_uint(text.substr(at + 1));
    if (!a || !b) return bad(std::string(what) + " '" + std::string(text) + "': not two non-negative integers");
    return std::pair{*a, *b};
}

}  // namespace

Result<std::optional<Camera>> parse_camera(std::string_view text) {
    if (text == "auto") return std::optional<Camera>{};
    const auto v = detail::split_floats(text);
    if (!v || v->size() != 3 || (*v)[2] <= 0)
        return bad("--camera '" + std::string(text) + "': expected auto or YAW,PITCH,DISTANCE with DISTANCE > 0");
    if (std::abs((*v)[1]) >= 90) return bad("--camera: pitch must lie strictly between -90 and 90 degrees");
    Camera c;
    c.yaw_deg = (*v)[0];
    c.pitch_deg = (*v)[1];
    c.distance = (*v)[2];
    return std::optional<Camera>{c};
}

Result<std::pair<std::uint32_t, std::uint32_t>> parse_size(std::string_view text) {
    auto p = parse_pair(text, 'x', "--size");
    if (!p) return p;
    if (p->first < 1 || p->first > 8192 || p->second < 1 || p->second > 8192)
        return bad("--size '" + std::string(text) + "': each side must be 1..8192");
    return p;
}

Result<DebugView> parse_debug_view(std::string_view text) {
    if (text == "none") return DebugView::None;
    if (text == "depth") return DebugView::Depth;
    if (text == "normals") return DebugView::Normals;
    return bad("--debug '" + std::string(text) + "': expected depth, normals or none");
}

Result<std::pair<std::uint32_t, std::uint32_t>> parse_pixel(std::string_view text) {
    return parse_pair(text, ',', "--pick");
}

Result<std::vector<float>> parse_floats(std::string_view text) {
    const auto v = detail::split_floats(text);
    if (!v || v->empty()) return bad("'" + std::string(text) + "': expected finite numbers separated by commas");
    return *v;
}

std::optional<Error> check_contact_sheet(const PreviewOptions& o) {
    if (o.turntable == 0) return std::nullopt;
    const auto columns = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(o.turntable))));
    const std::uint64_t rows = (o.turntable + columns - 1) / columns;
    const std::uint64_t sheet_w = columns * o.width, sheet_h = rows * o.height;
    if (sheet_w <= vmesh::kMaxPngEdge && sheet_h <= vmesh::kMaxPngEdge) return std::nullopt;
    return bad("--turntable " + std::to_string(o.turntable) + " at " + std::to_string(o.width) + "x" +
               std::to_string(o.height) + " makes a " + std::to_string(sheet_w) + "x" + std::to_string(sheet_h) +
               " contact sheet; a PNG is written up to " + std::to_string(vmesh::kMaxPngEdge) + " per side");
}

Result<PreviewReport> run_preview(const PreviewOptions& o) {
    Scene scene;
    auto mesh = load_mesh(o.model);
    if (!mesh) return mesh.error();
    scene.mesh = std::move(*mesh);
    if (o.environment) {
        auto env = load_environment(*o.environment);
        if (!env) return env.error();
        scene.environment = std::move(*env);
        scene.environment_from_file = true;
    } else {
        scene.environment = constant_environment(0.5f);
    }
    FrameOptions frame;
    frame.width = o.width;
    frame.height = o.height;
    if (o.lights) frame.lights = *o.lights;
    frame.fog = o.fog;
    frame.debug = o.debug;
    frame.morph_weights = o.morph_weights;
    if (!o.named_morph_weights.empty()) {
        std::string why;
        if (!named_morph_weights(scene.mesh, o.named_morph_weights, frame.morph_weights, why))
            return bad("--morph: " + why);
    }
    if (o.morph_weights.size() > scene.mesh.morph.targets.size())
        return bad("--morph has " + std::to_string(o.morph_weights.size()) + " weights but the mesh has " +
                   std::to_string(scene.mesh.morph.targets.size()) + " morph targets");
    // The LTC tables are read only when an area light needs them.
    if (has_area_light(frame.lights)) {
        if (!o.ltc) return make_error("MissingLtc", "a rect light needs --ltc ltc.bin", diag::ExitCode::CommandLine);
        auto t = load_ltc(*o.ltc);
        if (!t) return t.error();
        scene.ltc = std::move(*t);
    }
    if (auto refused = check_contact_sheet(o)) return *refused;
    const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
    frame.camera = o.camera ? *o.camera : auto_camera(scene_bounds(scene.mesh), aspect);
    if (o.camera) {
        // An explicit orbit looks at the scene's centre; clip planes follow the distance.
        const Bounds b = scene_bounds(scene.mesh);
        if (!b.empty()) frame.camera.target = b.center();
        frame.camera = fit_clip_planes(frame.camera, scene.mesh, aspect);
    }

    auto renderer = Renderer::create(scene);
    if (!renderer) return renderer.error();
    PreviewReport report;
    report.gl_renderer = (*renderer)->gl_renderer();
    if (o.print_stream) report.stream_text = dump((*renderer)->stream(frame), scene.mesh);
    if (o.pick) {
        auto id = (*renderer)->pick(frame, o.pick->first, o.pick->second);
        if (!id) return id.error();
        report.picked_node = *id;
        if (*id >= 0) report.picked = scene.mesh.nodes[static_cast<std::size_t>(*id)].name;
    }
    if (o.output.empty()) return report;
    Image out;
    if (o.turntable > 0) {
        std::vector<Image> tiles;
        for (std::uint32_t i = 0; i < o.turntable; ++i) {
            FrameOptions f = frame;
            f.camera = rotated(frame.camera, 360.0f * static_cast<float>(i) / static_cast<float>(o.turntable));
            if (o.camera) f.camera = fit_clip_planes(f.camera, scene.mesh, aspect);  // each view its own
            auto img = (*renderer)->render(f);
            if (!img) return img.error();
            tiles.push_back(std::move(*img));
        }
        const auto columns = static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(o.turntable))));
        out = contact_sheet(tiles, columns);
    } else {
        auto img = (*renderer)->render(frame);
        if (!img) return img.error();
        out = std::move(*img);
    }
    if (auto w = write_png(o.output, out); !w) return w.error();
    return report;
}

}  // namespace verve::runtime
