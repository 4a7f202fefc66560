// Private: the depth + normal prepass (the seed's v0.12 G-buffer prepass): the main pass's opaque
// and masked draws into a world-normal target and a packed linear-depth target. Nothing in the
// shading reads it yet (the seed keeps it for SSAO, SSR, contact shadows), so a frame runs it
// only when FrameOptions::debug asks for what it holds.
#pragma once

#include <GLES3/gl3.h>

#include "gl_program.h"
#include "verve/runtime/draw_stream.h"
#include "verve/runtime/image.h"

namespace verve::runtime::detail {

class Prepass {
  public:
    Prepass() = default;
    Prepass(const Prepass&) = delete;
    Prepass& operator=(const Prepass&) = delete;
    ~Prepass();

    struct View {
        Mat4 view_projection;
        Vec3 eye, forward;
        float far = 1;  // depths are stored over it
    };

    // Draws the stream's non-blended draws (no face culling) into w x h targets.
    Result<void> render(const Stream& stream, const vmesh::Mesh& mesh, std::uint32_t w, std::uint32_t h,
                        const View& view, const DrawSubmesh& draw);

    // Binds the prepass framebuffer for reading colour attachment 0 (normals) or 1 (depth).
    void select(bool depth) const;

  private:
    GLuint fbo_ = 0, normal_rb_ = 0, depth_color_rb_ = 0, depth_rb_ = 0;
    std::uint32_t w_ = 0, h_ = 0;
    ProgramCache programs_;
};

// The packed depth target read back as RGBA8 to grey: the stored view depth / far in 0..255
// (black at the eye, white at the far plane and behind every surface).
void unpack_depth_image(Image& image);

}  // namespace verve::runtime::detail
