#include "shadow_atlases.h"

#include <algorithm>

#include "gl_scene.h"
#include "verve/formats/vmesh.h"

namespace verve::runtime::detail {

namespace {

// Clip space [-1, 1] to [0, 1], then into tile (col, row) of a `cols` x `cols` atlas.
Mat4 tile_matrix(const Mat4& view_projection, std::uint32_t tile, std::uint32_t cols) {
    const float inv = 1.0f / static_cast<float>(cols);
    const float col = static_cast<float>(tile % cols), row = static_cast<float>(tile / cols);
    const Mat4 bias{0.5f, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0.5f, 0, 0.5f, 0.5f, 0.5f, 1};
    const Mat4 place{inv, 0, 0, 0, 0, inv, 0, 0, 0, 0, 1, 0, col * inv, row * inv, 0, 1};
    return multiply(place, multiply(bias, view_projection));
}

Result<void> complete(const char* what) {
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return make_error("GlError", std::string("the ") + what + " framebuffer is incomplete",
                          diag::ExitCode::Internal);
    return {};
}

}  // namespace

ShadowAtlases::~ShadowAtlases() {
    depth_programs_.clear();
    distance_programs_.clear();
    for (GLuint* f : {&depth_fbo_, &point_fbo_})
        if (*f) glDeleteFramebuffers(1, f);
    for (GLuint* t : {&depth_tex_, &point_tex_})
        if (*t) glDeleteTextures(1, t);
    if (point_depth_) glDeleteRenderbuffers(1, &point_depth_);
}

Result<void> ShadowAtlases::depth_target(std::uint32_t side) {
    if (depth_fbo_ && depth_side_ == side) {
        glBindFramebuffer(GL_FRAMEBUFFER, depth_fbo_);
        return {};
    }
    if (!depth_fbo_) {
        glGenFramebuffers(1, &depth_fbo_);
        glGenTextures(1, &depth_tex_);
    }
    glBindTexture(GL_TEXTURE_2D, depth_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, static_cast<GLsizei>(side), static_cast<GLsizei>(side), 0,
                 GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindFramebuffer(GL_FRAMEBUFFER, depth_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_tex_, 0);
    const GLenum none = GL_NONE;
    glDrawBuffers(1, &none);
    glReadBuffer(GL_NONE);
    if (auto c = complete("shadow depth atlas"); !c) return c;
    depth_side_ = side;
    return {};
}

Result<void> ShadowAtlases::point_target(std::uint32_t casters) {
    const std::uint32_t width = 3 * kPointTileSize, height = 2 * kPointTileSize * casters;
    if (point_fbo_ && point_height_ == height) {
        glBindFramebuffer(GL_FRAMEBUFFER, point_fbo_);
        return {};
    }
    if (!point_fbo_) {
        glGenFramebuffers(1, &point_fbo_);
        glGenTextures(1, &point_tex_);
        glGenRenderbuffers(1, &point_depth_);
    }
    glBindTexture(GL_TEXTURE_2D, point_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(width), static_cast<GLsizei>(height), 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, nullptr);
    // Packed distances must not be filtered: nearest, PCF in the shader.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindRenderbuffer(GL_RENDERBUFFER, point_depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, static_cast<GLsizei>(width),
                          static_cast<GLsizei>(height));
    glBindFramebuffer(GL_FRAMEBUFFER, point_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, point_tex_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, point_depth_);
    const GLenum color = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &color);
    if (auto c = complete("point shadow atlas"); !c) return c;
    point_height_ = height;
    return {};
}

Result<void> ShadowAtlases::render(const ShadowPlan& plan, const vmesh::Mesh& mesh, const DrawSubmesh& draw) {
    draws_ = 0;
    if (plan.passes.empty()) return {};
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    if (plan.depth_tiles > 0) {
        if (auto t = depth_target(plan.depth_columns * plan.depth_tile_size); !t) return t;
        glClear(GL_DEPTH_BUFFER_BIT);
    }
    if (plan.point_casters > 0) {
        if (auto t = point_target(plan.point_casters); !t) return t;
        glClearColor(1, 1, 1, 1);  // unpacks to >= 1: nothing closer than the far distance
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    for (const ShadowPass& pass : plan.passes) {
        const bool point = pass.kind == LightKind::Point;
        if (point) {
            glBindFramebuffer(GL_FRAMEBUFFER, point_fbo_);
            const auto s = static_cast<GLint>(kPointTileSize);
            glViewport(static_cast<GLint>(pass.tile % 3) * s, static_cast<GLint>(pass.tile / 3) * s, s, s);
            glDisable(GL_POLYGON_OFFSET_FILL);
        } else {
            glBindFramebuffer(GL_FRAMEBUFFER, depth_fbo_);
            const auto s = static_cast<GLint>(plan.depth_tile_size);
            glViewport(static_cast<GLint>(pass.tile % plan.depth_columns) * s,
                       static_cast<GLint>(pass.tile / plan.depth_columns) * s, s, s);
            glEnable(GL_POLYGON_OFFSET_FILL);
            glPolygonOffset(1.5f, 2.0f);
        }
        for (std::uint32_t s = 0; s < mesh.submeshes.size(); ++s) {
            const vmesh::Submesh& sub = mesh.submeshes[s];
            if (mesh.materials[sub.material].alpha_mode == vmesh::AlphaMode::Blend) continue;
            if (sub.node >= pass.visible.size() || !pass.visible[sub.node]) continue;
            const std::uint32_t key = sub.variant_bits & kGeometryBits;
            auto p = point ? cached_program(distance_programs_, key, point_distance_shader(key))
                           : cached_program(depth_programs_, key, shadow_shader(key));
            if (!p) return p.error();
            glUseProgram((*p)->id());
            glUniformMatrix4fv((*p)->uniform("u_view_proj"), 1, GL_FALSE, pass.view_projection.data());
            if (point) glUniform4f((*p)->uniform("u_point_light"), pass.eye.x, pass.eye.y, pass.eye.z, pass.far);
            draw(**p, s);
            ++draws_;
        }
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    return check_gl("shadow passes");
}

void ShadowAtlases::bind(Program& p, const ShadowPlan& plan, Vec3 forward, GLint depth_unit, GLint point_unit) const {
    if (plan.depth_tiles > 0) {
        GLfloat matrices[16 * kMaxDepthTiles] = {}, rects[4 * kMaxDepthTiles] = {}, bias[2 * kMaxDepthTiles] = {};
        GLfloat cascade_far[kMaxCascades] = {};
        const float inv = 1.0f / static_cast<float>(plan.depth_columns);
        for (const ShadowPass& pass : plan.passes) {
            if (pass.kind == LightKind::Point || pass.tile >= static_cast<std::uint32_t>(kMaxDepthTiles)) continue;
            const std::uint32_t t = pass.tile;
            const Mat4 m = tile_matrix(pass.view_projection, t, plan.depth_columns);
            std::copy(m.begin(), m.end(), matrices + 16 * t);
            const float col = static_cast<float>(t % plan.depth_columns),
                        row = static_cast<float>(t / plan.depth_columns);
            rects[4 * t] = col * inv;
            rects[4 * t + 1] = row * inv;
            rects[4 * t + 2] = (col + 1) * inv;
            rects[4 * t + 3] = (row + 1) * inv;
            if (pass.kind == LightKind::Directional) {
                // Orthographic: a quarter texel along the normal, 1.2 texels of depth.
                bias[2 * t] = 0.25f * pass.texel_world;
                bias[2 * t + 1] = 1.2f * pass.texel_world / (pass.far - pass.near);
            } else {
                // Perspective (spot, rect): 1 cm along the normal, 0.0005 of window depth.
                bias[2 * t] = 0.01f;
                bias[2 * t + 1] = 0.0005f;
            }
            if (pass.cascade >= 0) cascade_far[pass.cascade] = pass.split_far;
        }
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + depth_unit));
        glBindTexture(GL_TEXTURE_2D, depth_tex_);
        glUniform1i(p.uniform("u_shadow_atlas"), depth_unit);
        glUniformMatrix4fv(p.uniform("u_tile_matrix"), kMaxDepthTiles, GL_FALSE, matrices);
        glUniform4fv(p.uniform("u_tile_rect"), kMaxDepthTiles, rects);
        glUniform2fv(p.uniform("u_tile_bias"), kMaxDepthTiles, bias);
        glUniform1f(p.uniform("u_atlas_texel"), 1.0f / static_cast<float>(depth_side_));
        glUniform1i(p.uniform("u_sun_cascades"), plan.sun_cascades);
        glUniform1fv(p.uniform("u_cascade_far"), kMaxCascades, cascade_far);
        glUniform3f(p.uniform("u_view_forward"), forward.x, forward.y, forward.z);
        glUniform1iv(p.uniform("u_slot_tile"), 4, plan.slot_tile.data());
        glUniform1i(p.uniform("u_rect_tile"), plan.rect_tile);
    }
    if (plan.point_casters > 0) {
        GLfloat lights[4 * kMaxPointCasters] = {}, right[18], up[18];
        for (const ShadowPass& pass : plan.passes) {
            if (pass.kind != LightKind::Point) continue;
            const std::uint32_t c = pass.tile / 6;
            lights[4 * c] = pass.eye.x;
            lights[4 * c + 1] = pass.eye.y;
            lights[4 * c + 2] = pass.eye.z;
            lights[4 * c + 3] = pass.far;
        }
        for (std::size_t f = 0; f < 6; ++f) {
            // look_at's side and up vectors, so the lookup inverts exactly what the pass drew.
            const CubeFace& cf = cube_faces()[f];
            const Vec3 s = normalize(cross(cf.forward, cf.up)), u = cross(s, cf.forward);
            right[3 * f] = s.x;
            right[3 * f + 1] = s.y;
            right[3 * f + 2] = s.z;
            up[3 * f] = u.x;
            up[3 * f + 1] = u.y;
            up[3 * f + 2] = u.z;
        }
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + point_unit));
        glBindTexture(GL_TEXTURE_2D, point_tex_);
        glUniform1i(p.uniform("u_point_atlas"), point_unit);
        glUniform4fv(p.uniform("u_point_light"), kMaxPointCasters, lights);
        glUniform3fv(p.uniform("u_face_right"), 6, right);
        glUniform3fv(p.uniform("u_face_up"), 6, up);
        glUniform1iv(p.uniform("u_slot_point"), 4, plan.slot_point.data());
    }
}

}  // namespace verve::runtime::detail
