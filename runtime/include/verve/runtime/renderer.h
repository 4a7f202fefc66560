// Replays draw-command streams on an OpenGL ES 3.0 context with GLSL ES 3.00 programs, using
// only what WebGL2 offers (no extensions): Cook-Torrance GGX with height-correlated Smith and
// Schlick Fresnel, image-based lighting from the venv (prefiltered specular cube by roughness, SH
// irradiance, split-sum DFG with multiple-scattering energy compensation), directional, point,
// spot and a single-sided rect light (LTC), each casting a shadow when asked (shadow_plan.h:
// cascades for the directional light, omnidirectional point shadows, 3x3 PCF everywhere),
// distance fog, sRGB texture formats, ACES tonemapping and an sRGB framebuffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "verve/runtime/camera.h"
#include "verve/runtime/draw_stream.h"
#include "verve/runtime/error.h"
#include "verve/runtime/fog.h"
#include "verve/runtime/image.h"
#include "verve/runtime/lights.h"
#include "verve/runtime/scene.h"

namespace verve::runtime {

// What render() returns: the shaded frame, or what the depth + normal prepass holds (world
// normal * 0.5 + 0.5 as RGB, or grey = view depth / far plane, the background white).
enum class DebugView { None, Depth, Normals };

// What one frame shows. Immutable input of render().
struct FrameOptions {
    std::uint32_t width = 128;  // pixels, 1..8192
    std::uint32_t height = 128;
    Camera camera;
    std::vector<Light> lights = default_lights();
    // Weight per morph target of Mesh::morph.targets (missing entries: the target's default
    // weight). Per draw the 8 largest |weight| of the submesh's targets are active.
    std::vector<float> morph_weights;
    bool tonemap = true;                   // ACES (Hill's RRT+ODT fit); false: linear radiance clamped to [0, 1]
    float exposure = 1.0f;                 // multiplies radiance before the tonemap
    bool background = true;                // draw the environment behind the scene
    std::uint32_t shadow_map_size = 1024;  // a depth atlas tile, 16..4096 (point tiles are 512)
    int max_cascades = kMaxCascades;       // 1..4: the directional light's cascades at most
    bool cull = true;                      // per-node frustum culling, of the main and of every shadow pass
    Fog fog;                               // none by default
    DebugView debug = DebugView::None;
};

struct FrameStats {
    std::size_t draws = 0;  // of the main pass
    std::size_t programs = 0;
    std::size_t culled_nodes = 0;
    std::size_t shadow_passes = 0;
    std::size_t shadow_draws = 0;
};

// GPU memory the uploaded scene holds, in bytes, as uploaded: vertex streams as stored
// (quantized ones stay quantized), indices, texture levels, the morph atlas, instance records.
// Data a vmesh 1.2 file shares (texture levels, geometry) counts once, as it is uploaded once.
// Not counted: the environment, DFG and LTC tables, shadow atlases and framebuffers.
struct GpuBytes {
    std::size_t vertex = 0;
    std::size_t index = 0;
    std::size_t textures = 0;
    std::size_t morph_atlas = 0;
    std::size_t instances = 0;
    std::size_t total() const { return vertex + index + textures + morph_atlas + instances; }
};

class Renderer {
  public:
    // Creates its own headless context and uploads the scene (buffers, textures, cube, SH, DFG
    // table, LTC tables when present). `scene` must outlive the renderer. Errors: see GlContext,
    // and GlError when an upload fails.
    static Result<std::unique_ptr<Renderer>> create(const Scene& scene);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // The stream a frame replays (the same function render() uses).
    Stream stream(const FrameOptions& frame) const;

    // Renders one frame. Errors: BadOption (size, an area light without LTC tables: MissingLtc),
    // ShaderCompile/ShaderLink (with the GLSL log), GlError (glGetError after a pass).
    Result<Image> render(const FrameOptions& frame);

    // The node under pixel (x, y) (x right, y down from the top-left), or -1 for the background.
    Result<int> pick(const FrameOptions& frame, std::uint32_t x, std::uint32_t y);

    FrameStats last_stats() const;
    GpuBytes gpu_bytes() const;
    std::string gl_renderer() const;

    struct Impl;

  private:
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace verve::runtime
