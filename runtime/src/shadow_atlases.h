// Private: the GL side of shadow_plan.h: the depth atlas and the point distance atlas, their
// passes, and the uniforms the PBR program reads them with (runtime/shaders/shadow_lookup.glsl).
#pragma once

#include <GLES3/gl3.h>

#include "gl_program.h"
#include "verve/runtime/error.h"
#include "verve/runtime/shadow_plan.h"

namespace verve::runtime::detail {

inline constexpr int kMaxDepthTiles = kMaxCascades + 4 + 1;  // cascades, punctual slots, rect

class ShadowAtlases {
  public:
    ShadowAtlases() = default;
    ShadowAtlases(const ShadowAtlases&) = delete;
    ShadowAtlases& operator=(const ShadowAtlases&) = delete;
    ~ShadowAtlases();

    // Renders every pass of the plan into its tile (each pass draws only its visible nodes'
    // opaque and masked submeshes). Leaves the atlases' framebuffers bound. Errors: GlError,
    // ShaderCompile/ShaderLink.
    Result<void> render(const ShadowPlan& plan, const vmesh::Mesh& mesh, const DrawSubmesh& draw);

    // Binds the atlases to units `depth_unit` and `point_unit` and sets the lookup uniforms of a
    // PBR program for the plan last rendered; `forward` is the camera's view direction.
    void bind(Program& p, const ShadowPlan& plan, Vec3 forward, GLint depth_unit, GLint point_unit) const;

    std::size_t draws() const { return draws_; }

  private:
    Result<void> depth_target(std::uint32_t side);
    Result<void> point_target(std::uint32_t casters);

    GLuint depth_fbo_ = 0, depth_tex_ = 0;
    std::uint32_t depth_side_ = 0;
    GLuint point_fbo_ = 0, point_tex_ = 0, point_depth_ = 0;
    std::uint32_t point_height_ = 0;
    ProgramCache depth_programs_, distance_programs_;
    std::size_t draws_ = 0;
};

}  // namespace verve::runtime::detail
