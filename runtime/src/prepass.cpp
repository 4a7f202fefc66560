#include "prepass.h"

#include <algorithm>
#include <cmath>

#include "gl_scene.h"

namespace verve::runtime::detail {

Prepass::~Prepass() {
    programs_.clear();
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    for (GLuint* r : {&normal_rb_, &depth_color_rb_, &depth_rb_})
        if (*r) glDeleteRenderbuffers(1, r);
}

Result<void> Prepass::render(const Stream& stream, const vmesh::Mesh& mesh, std::uint32_t w, std::uint32_t h,
                             const View& view, const DrawSubmesh& draw) {
    if (!fbo_) {
        glGenFramebuffers(1, &fbo_);
        glGenRenderbuffers(1, &normal_rb_);
        glGenRenderbuffers(1, &depth_color_rb_);
        glGenRenderbuffers(1, &depth_rb_);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    if (w != w_ || h != h_) {
        const auto gw = static_cast<GLsizei>(w), gh = static_cast<GLsizei>(h);
        glBindRenderbuffer(GL_RENDERBUFFER, normal_rb_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, gw, gh);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_color_rb_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, gw, gh);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, gw, gh);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, normal_rb_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, depth_color_rb_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return make_error("GlError", "the prepass framebuffer is incomplete", diag::ExitCode::Internal);
        w_ = w;
        h_ = h;
    }
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    glViewport(0, 0, static_cast<GLsizei>(w), static_cast<GLsizei>(h));
    const GLfloat normal_clear[4] = {0, 0, 0, 1}, depth_clear[4] = {1, 1, 1, 1};
    glDepthMask(GL_TRUE);
    glClearBufferfv(GL_COLOR, 0, normal_clear);
    glClearBufferfv(GL_COLOR, 1, depth_clear);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    for (const Command& c : stream.commands) {
        if (c.op != Op::DrawPbr && c.op != Op::DrawPbrInstanced) continue;
        const vmesh::Submesh& sub = mesh.submeshes[c.submesh];
        if (mesh.materials[sub.material].alpha_mode == vmesh::AlphaMode::Blend) continue;
        const std::uint32_t key = sub.variant_bits & kGeometryBits;
        auto p = cached_program(programs_, key, prepass_shader(key));
        if (!p) return p.error();
        glUseProgram((*p)->id());
        glUniformMatrix4fv((*p)->uniform("u_view_proj"), 1, GL_FALSE, view.view_projection.data());
        glUniform3f((*p)->uniform("u_camera_pos"), view.eye.x, view.eye.y, view.eye.z);
        glUniform3f((*p)->uniform("u_view_forward"), view.forward.x, view.forward.y, view.forward.z);
        glUniform1f((*p)->uniform("u_far"), view.far);
        glUniform1i((*p)->uniform("u_has_normals"),
                    sub.attributes[static_cast<int>(vmesh::Attribute::Normal)].empty() ? 0 : 1);
        draw(**p, c.submesh);
    }
    return check_gl("prepass");
}

void Prepass::select(bool depth) const {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glReadBuffer(depth ? GL_COLOR_ATTACHMENT1 : GL_COLOR_ATTACHMENT0);
}

void unpack_depth_image(Image& image) {
    for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
        const double v = image.rgba[i] / 255.0 + image.rgba[i + 1] / 65025.0 + image.rgba[i + 2] / 16581375.0 +
                         image.rgba[i + 3] / 4228250625.0;
        const auto grey = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
        image.rgba[i] = image.rgba[i + 1] = image.rgba[i + 2] = grey;
        image.rgba[i + 3] = 255;
    }
}

}  // namespace verve::runtime::detail
