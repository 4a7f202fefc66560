// The GL side: replays a draw-command stream (draw_stream.h) with the variant programs.
#include "verve/runtime/renderer.h"

#include <GLES3/gl3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numeric>

#include "gl_program.h"
#include "gl_scene.h"
#include "prepass.h"
#include "shadow_atlases.h"
#include "verve/runtime/gl_context.h"
#include "verve/runtime/morph.h"
#include "verve/runtime/shader_variant.h"

namespace verve::runtime {

using detail::Program;

namespace {

// Texture units, fixed for every program.
enum Unit : GLint {
    kUnitBase = 0,
    kUnitMr,
    kUnitNormal,
    kUnitEmissive,
    kUnitOcclusion,
    kUnitEnv,
    kUnitDfg,
    kUnitShadow,
    kUnitLtc1,
    kUnitLtc2,
    kUnitMorph,
    kUnitPointShadow,
};

Mat4 inverse(const Mat4& m) {
    // Cofactor expansion (as in MESA's gluInvertMatrix); m is invertible for our cameras.
    Mat4 inv{};
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] +
             m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] -
             m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] +
             m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] -
              m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] -
             m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] +
             m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] -
             m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] +
              m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] +
             m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] -
             m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] +
              m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] -
              m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] -
             m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] +
             m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] -
              m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] -
              m[8] * m[2] * m[5];
    const float det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    for (float& v : inv) v /= det;
    return inv;
}

}  // namespace

struct Renderer::Impl {
    std::unique_ptr<GlContext> context;
    const Scene* scene = nullptr;
    detail::GpuScene gpu;
    std::map<std::pair<std::uint32_t, std::uint32_t>, Program> pbr_programs;  // (bits, features)
    detail::ProgramCache pick_programs;
    Program background;
    GLuint fbo = 0, color_rb = 0, depth_rb = 0;
    std::uint32_t fbo_w = 0, fbo_h = 0;
    GLenum fbo_format = 0;
    detail::ShadowAtlases shadows;
    detail::Prepass prepass;
    FrameStats stats;

    ~Impl() {
        context->make_current();
        pbr_programs.clear();
        pick_programs.clear();
        background = Program();
        if (fbo) glDeleteFramebuffers(1, &fbo);
        if (color_rb) glDeleteRenderbuffers(1, &color_rb);
        if (depth_rb) glDeleteRenderbuffers(1, &depth_rb);
    }

    Result<Program*> get(detail::ProgramCache& cache, std::uint32_t key, const ShaderSource& src) {
        return detail::cached_program(cache, key, src);
    }

    Result<Program*> pbr(std::uint32_t bits, const SceneFeatures& f) {
        const std::pair<std::uint32_t, std::uint32_t> key{
            bits, (f.shadow ? 1u : 0u) | (f.area_light ? 2u : 0u) | (f.point_shadow ? 4u : 0u) | (f.fog ? 8u : 0u)};
        auto it = pbr_programs.find(key);
        if (it == pbr_programs.end()) {
            auto p = Program::build(pbr_shader(bits, f));
            if (!p) return p.error();
            it = pbr_programs.emplace(key, std::move(*p)).first;
        }
        return &it->second;
    }

    Result<void> target(std::uint32_t w, std::uint32_t h, GLenum format) {
        if (fbo && fbo_w == w && fbo_h == h && fbo_format == format) {
            glBindFramebuffer(GL_FRAMEBUFFER, fbo);
            return {};
        }
        if (!fbo) {
            glGenFramebuffers(1, &fbo);
            glGenRenderbuffers(1, &color_rb);
            glGenRenderbuffers(1, &depth_rb);
        }
        glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, format, static_cast<GLsizei>(w), static_cast<GLsizei>(h));
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, static_cast<GLsizei>(w), static_cast<GLsizei>(h));
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return make_error("GlError", "the colour framebuffer is incomplete", diag::ExitCode::Internal);
        fbo_w = w;
        fbo_h = h;
        fbo_format = format;
        return {};
    }

    void set_morph(Program& p, const vmesh::Submesh& s, const FrameOptions& frame) {
        if (!(s.variant_bits & vmesh::kVariantMorph)) return;
        const std::vector<MorphInfluence> active = active_influences(scene->mesh, s, frame.morph_weights);
        GLint targets[kMaxMorphInfluences] = {};
        GLfloat weights[kMaxMorphInfluences] = {};
        GLfloat steps[3 * kMaxMorphInfluences];  // the raw encodings' texels are the deltas: steps of 1
        std::fill(std::begin(steps), std::end(steps), 1.0f);
        const vmesh::MorphAtlas& atlas = scene->mesh.morph;
        const bool coded = atlas.encoding == vmesh::MorphEncoding::Int16Meshopt;
        for (std::size_t k = 0; k < active.size(); ++k) {
            targets[k] = static_cast<GLint>(active[k].target);
            weights[k] = active[k].weight;
            // The coded atlas holds codes: the step of each delta kind of the influence's record.
            const std::size_t record = std::size_t{s.morph_first_target} + active[k].target;
            if (coded && record < atlas.steps.size()) std::copy_n(atlas.steps[record].data(), 3, steps + 3 * k);
        }
        glUniform1i(p.uniform("u_morph_count"), static_cast<GLint>(active.size()));
        glUniform1iv(p.uniform("u_morph_target"), kMaxMorphInfluences, targets);
        glUniform1fv(p.uniform("u_morph_weight"), kMaxMorphInfluences, weights);
        glUniform3fv(p.uniform("u_morph_step"), kMaxMorphInfluences, steps);
        glUniform1i(p.uniform("u_morph_encoding"), static_cast<GLint>(gpu.morph_encoding));
        glUniform1i(p.uniform("u_morph_base"), static_cast<GLint>(s.morph_base_texel));
        glUniform1i(p.uniform("u_morph_tpv"), static_cast<GLint>(s.morph_texels_per_vertex));
        glUniform1i(p.uniform("u_vertex_count"), static_cast<GLint>(s.vertex_count));
        glUniform1i(p.uniform("u_morph_atlas"), kUnitMorph);
        glActiveTexture(GL_TEXTURE0 + kUnitMorph);
        glBindTexture(GL_TEXTURE_2D, gpu.morph_atlas);
    }

    void draw_elements(const Command& c) {
        const detail::GpuSubmesh& g = gpu.submeshes[c.submesh];
        glBindVertexArray(g.vao);
        if (c.op == Op::DrawPbrInstanced)
            glDrawElementsInstanced(GL_TRIANGLES, static_cast<GLsizei>(c.index_count), g.index_type, nullptr,
                                    static_cast<GLsizei>(c.instance_count));
        else
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(c.index_count), g.index_type, nullptr);
        ++stats.draws;
    }

    // The decode of the submesh's compact streams (docs/formats/vmesh.md, "Compact geometry"):
    // every program's vertex stage reads these, identity values for float32 streams.
    static void set_stream_decode(Program& p, const vmesh::Submesh& s) {
        using vmesh::Attribute;
        using vmesh::StreamFormat;
        const vmesh::GeometryEncoding& g = s.geometry;
        glUniform4f(p.uniform("u_position_decode"), g.position_offset[0], g.position_offset[1], g.position_offset[2],
                    g.position_scale);
        glUniform4fv(p.uniform("u_uv_decode"), 2, g.uv_transform[0].data());
        const auto oct = [&](Attribute a) {
            const StreamFormat f = g.formats[static_cast<std::size_t>(a)];
            return f == StreamFormat::Oct8 || f == StreamFormat::Oct16 ? 1 : 0;
        };
        glUniform1i(p.uniform("u_oct_normal"), oct(Attribute::Normal));
        glUniform1i(p.uniform("u_oct_tangent"), oct(Attribute::Tangent));
    }

    void set_default_attributes(const vmesh::Submesh& s) {
        // Absent streams read the generic attribute value instead.
        using vmesh::Attribute;
        if (s.attributes[static_cast<int>(Attribute::Color)].empty()) glVertexAttrib4f(kLocColor, 1, 1, 1, 1);
        if (s.attributes[static_cast<int>(Attribute::Uv0)].empty()) glVertexAttrib4f(kLocUv0, 0, 0, 0, 1);
        if (s.attributes[static_cast<int>(Attribute::Uv1)].empty()) glVertexAttrib4f(kLocUv1, 0, 0, 0, 1);
        if (s.attributes[static_cast<int>(Attribute::Normal)].empty()) glVertexAttrib4f(kLocNormal, 0, 0, 1, 0);
    }

    // A material map: the record's texture (shared data: the owner's) through the record's
    // sampler object; the white texture through its own parameters (sampler 0). Units 0..4 hold
    // material maps only, so their samplers never reach another texture.
    void bind_map(Program& p, const char* name, GLint unit, std::int32_t texture) {
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
        const auto t = static_cast<std::size_t>(texture);
        glBindTexture(GL_TEXTURE_2D, texture >= 0 ? gpu.textures[t] : gpu.white);
        glBindSampler(static_cast<GLuint>(unit), texture >= 0 ? gpu.samplers[t] : 0);
        glUniform1i(p.uniform(name), unit);
    }

    void set_material(Program& p, const vmesh::Submesh& s) {
        const vmesh::Material& m = scene->mesh.materials[s.material];
        using vmesh::TextureSlot;
        bind_map(p, "u_base_map", kUnitBase, s.textures[static_cast<int>(TextureSlot::Base)]);
        bind_map(p, "u_mr_map", kUnitMr, s.textures[static_cast<int>(TextureSlot::MetallicRoughness)]);
        bind_map(p, "u_occlusion_map", kUnitOcclusion, s.textures[static_cast<int>(TextureSlot::Occlusion)]);
        if (s.variant_bits & vmesh::kVariantNormalMap) {
            bind_map(p, "u_normal_map", kUnitNormal, s.textures[static_cast<int>(TextureSlot::Normal)]);
            glUniform1f(p.uniform("u_normal_scale"), m.normal_scale);
        }
        if (s.variant_bits & vmesh::kVariantEmissive)
            bind_map(p, "u_emissive_map", kUnitEmissive, s.textures[static_cast<int>(TextureSlot::Emissive)]);
        const float es = m.emissive_strength;
        glUniform3f(p.uniform("u_emissive"), m.emissive_factor[0] * es, m.emissive_factor[1] * es,
                    m.emissive_factor[2] * es);
        glUniform4fv(p.uniform("u_base_factor"), 1, m.base_color_factor.data());
        glUniform2f(p.uniform("u_metal_rough"), m.metallic_factor, m.roughness_factor);
        glUniform1f(p.uniform("u_occlusion_strength"),
                    s.textures[static_cast<int>(TextureSlot::Occlusion)] >= 0 ? m.occlusion_strength : 0.0f);
        glUniform1f(p.uniform("u_alpha_cutoff"), m.alpha_cutoff);
        glUniform1i(p.uniform("u_alpha_mode"), static_cast<GLint>(m.alpha_mode));
        glUniform1i(p.uniform("u_has_normals"),
                    s.attributes[static_cast<int>(vmesh::Attribute::Normal)].empty() ? 0 : 1);
        float matrices[30];
        GLint sets[5];
        for (int k = 0; k < 5; ++k) {
            std::copy(m.slots[static_cast<std::size_t>(k)].matrix.begin(),
                      m.slots[static_cast<std::size_t>(k)].matrix.end(), matrices + 6 * k);
            sets[k] = static_cast<GLint>(m.slots[static_cast<std::size_t>(k)].texcoord);
        }
        glUniformMatrix3x2fv(p.uniform("u_uv_matrix"), 5, GL_FALSE, matrices);
        glUniform1iv(p.uniform("u_uv_set"), 5, sets);
        // Face culling: single-sided meshes cull back faces, except instanced draws, whose mirrored
        // instances wind clockwise (the shader flips facing by the matrix's determinant).
        if (m.double_sided || (s.variant_bits & vmesh::kVariantInstanced))
            glDisable(GL_CULL_FACE);
        else
            glEnable(GL_CULL_FACE);
        if (m.alpha_mode == vmesh::AlphaMode::Blend) {
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
        } else {
            glDisable(GL_BLEND);
            glDepthMask(GL_TRUE);
        }
    }

    void set_lights(Program& p, const std::vector<Light>& lights) {
        const LightSlots slots = light_slots(lights);
        if (slots.sun >= 0) {
            const Light& l = lights[static_cast<std::size_t>(slots.sun)];
            const Vec3 c = l.color * l.intensity;
            glUniform3f(p.uniform("u_sun_dir"), l.direction.x, l.direction.y, l.direction.z);
            glUniform3f(p.uniform("u_sun_color"), c.x, c.y, c.z);
        }
        if (slots.rect >= 0) {
            const Light& l = lights[static_cast<std::size_t>(slots.rect)];
            const Vec3 c = l.color * l.intensity;
            glUniform3f(p.uniform("u_rect_pos"), l.position.x, l.position.y, l.position.z);
            glUniform3f(p.uniform("u_rect_ex"), l.ex.x, l.ex.y, l.ex.z);
            glUniform3f(p.uniform("u_rect_ey"), l.ey.x, l.ey.y, l.ey.z);
            glUniform3f(p.uniform("u_rect_color"), c.x, c.y, c.z);
        }
        GLfloat pos[16] = {}, color[16] = {}, dir[12] = {}, cone[8] = {};
        const int count = static_cast<int>(slots.punctual.size());
        for (int k = 0; k < count; ++k) {
            const Light& l = lights[static_cast<std::size_t>(slots.punctual[static_cast<std::size_t>(k)])];
            const Vec3 c = l.color * l.intensity;
            pos[4 * k] = l.position.x;
            pos[4 * k + 1] = l.position.y;
            pos[4 * k + 2] = l.position.z;
            pos[4 * k + 3] = l.range;
            color[4 * k] = c.x;
            color[4 * k + 1] = c.y;
            color[4 * k + 2] = c.z;
            color[4 * k + 3] = l.kind == LightKind::Point ? 0.0f : l.kind == LightKind::Spot ? 1.0f : 2.0f;
            dir[3 * k] = l.direction.x;
            dir[3 * k + 1] = l.direction.y;
            dir[3 * k + 2] = l.direction.z;
            constexpr float kDeg = 3.14159265f / 180.0f;
            cone[2 * k] = std::cos(l.inner_deg * kDeg);
            cone[2 * k + 1] = std::cos(l.outer_deg * kDeg);
        }
        glUniform1i(p.uniform("u_has_sun"), slots.sun >= 0 ? 1 : 0);
        glUniform1i(p.uniform("u_light_count"), count);
        glUniform4fv(p.uniform("u_light_pos"), kMaxPunctualLights, pos);
        glUniform4fv(p.uniform("u_light_color"), kMaxPunctualLights, color);
        glUniform3fv(p.uniform("u_light_dir"), kMaxPunctualLights, dir);
        glUniform2fv(p.uniform("u_light_cone"), kMaxPunctualLights, cone);
    }

    void bind_ibl(Program& p, const Stream& stream, Vec3 forward) {
        glActiveTexture(GL_TEXTURE0 + kUnitEnv);
        glBindTexture(GL_TEXTURE_CUBE_MAP, gpu.env_cube);
        glUniform1i(p.uniform("u_env"), kUnitEnv);
        // The file's roughness-to-lod mapping (venv 1.2 chains may stop above 1 x 1).
        glUniform1f(p.uniform("u_env_max_lod"), venv::max_lod(scene->environment));
        glUniform1f(p.uniform("u_env_scale"), scene->environment.radiance_scale);
        GLfloat sh[27];
        for (int i = 0; i < 9; ++i)
            for (int c = 0; c < 3; ++c)
                sh[3 * i + c] = scene->environment.sh[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
        glUniform3fv(p.uniform("u_sh"), 9, sh);
        glActiveTexture(GL_TEXTURE0 + kUnitDfg);
        glBindTexture(GL_TEXTURE_2D, gpu.dfg);
        glUniform1i(p.uniform("u_dfg"), kUnitDfg);
        if (stream.features.shadow || stream.features.point_shadow)
            shadows.bind(p, stream.shadows, forward, kUnitShadow, kUnitPointShadow);
        if (stream.features.area_light) {
            glActiveTexture(GL_TEXTURE0 + kUnitLtc1);
            glBindTexture(GL_TEXTURE_2D, gpu.ltc1);
            glActiveTexture(GL_TEXTURE0 + kUnitLtc2);
            glBindTexture(GL_TEXTURE_2D, gpu.ltc2);
            glUniform1i(p.uniform("u_ltc1"), kUnitLtc1);
            glUniform1i(p.uniform("u_ltc2"), kUnitLtc2);
            glUniform1f(p.uniform("u_ltc_size"), static_cast<float>(gpu.ltc_size));
        }
    }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const Scene& scene) {
    auto context = GlContext::create();
    if (!context) return context.error();
    auto impl = std::make_unique<Impl>();
    impl->context = std::move(*context);
    impl->scene = &scene;
    if (auto up = detail::upload_scene(scene, impl->gpu); !up) return up.error();
    return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Stream Renderer::stream(const FrameOptions& frame) const {
    const float aspect = static_cast<float>(frame.width) / static_cast<float>(std::max(1u, frame.height));
    StreamInput in;
    in.mesh = &impl_->scene->mesh;
    in.view_projection = multiply(projection_matrix(frame.camera, aspect), view_matrix(frame.camera));
    in.eye = eye_position(frame.camera);
    in.lights = frame.lights;
    in.ibl_levels = impl_->gpu.env_levels;
    in.cull = frame.cull;
    in.camera = frame.camera;
    in.aspect = aspect;
    in.shadow_tile_size = frame.shadow_map_size;
    in.max_cascades = frame.max_cascades;
    in.fog = frame.fog.mode != FogMode::None;
    return build_stream(in);
}

namespace {

Result<void> check_frame(const FrameOptions& frame, bool has_ltc) {
    if (frame.width < 1 || frame.width > 8192 || frame.height < 1 || frame.height > 8192)
        return make_error("BadOption", "the frame size must be 1..8192 on each side", diag::ExitCode::CommandLine);
    if (frame.shadow_map_size < 16 || frame.shadow_map_size > 4096)
        return make_error("BadOption", "the shadow map size must be 16..4096", diag::ExitCode::CommandLine);
    if (frame.max_cascades < 1 || frame.max_cascades > kMaxCascades)
        return make_error("BadOption", "the cascade count must be 1..4", diag::ExitCode::CommandLine);
    if (has_area_light(frame.lights) && !has_ltc)
        return make_error("MissingLtc", "a rect light needs LTC tables (--ltc ltc.bin)", diag::ExitCode::CommandLine);
    return {};
}

Image read_back(std::uint32_t w, std::uint32_t h) {
    Image image;
    image.width = w;
    image.height = h;
    image.rgba.resize(std::size_t{w} * h * 4);
    std::vector<std::uint8_t> rows(image.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, static_cast<GLsizei>(w), static_cast<GLsizei>(h), GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    // GL's row 0 is the bottom; images are stored top first.
    for (std::uint32_t y = 0; y < h; ++y)
        std::copy_n(&rows[std::size_t{h - 1 - y} * w * 4], std::size_t{w} * 4, &image.rgba[std::size_t{y} * w * 4]);
    return image;
}

}  // namespace

Result<Image> Renderer::render(const FrameOptions& frame) {
    Impl& m = *impl_;
    if (auto ok = check_frame(frame, m.gpu.ltc_size > 0); !ok) return ok.error();
    m.context->make_current();
    m.stats = {};
    const Stream s = stream(frame);
    const float aspect = static_cast<float>(frame.width) / static_cast<float>(frame.height);
    const Mat4 view_proj = multiply(projection_matrix(frame.camera, aspect), view_matrix(frame.camera));
    const Vec3 eye = eye_position(frame.camera);

    const Vec3 forward = normalize(frame.camera.target - eye);
    const detail::DrawSubmesh draw = [&m, &frame](Program& p, std::uint32_t submesh) {
        const vmesh::Submesh& sub = m.scene->mesh.submeshes[submesh];
        m.set_morph(p, sub, frame);
        m.set_default_attributes(sub);
        m.set_stream_decode(p, sub);
        const vmesh::Node& node = m.scene->mesh.nodes[sub.node];
        Command c;
        c.op = node.instance_count > 0 ? Op::DrawPbrInstanced : Op::DrawPbr;
        c.submesh = submesh;
        c.index_count = static_cast<std::uint32_t>(sub.indices.size());
        c.instance_count = node.instance_count;
        m.draw_elements(c);
    };
    if (frame.debug != DebugView::None) {  // the prepass alone: no shadow is seen
        const detail::Prepass::View view{view_proj, eye, forward, frame.camera.far};
        if (auto pp = m.prepass.render(s, m.scene->mesh, frame.width, frame.height, view, draw); !pp) return pp.error();
        m.prepass.select(frame.debug == DebugView::Depth);
        Image image = read_back(frame.width, frame.height);
        if (auto e = detail::check_gl("prepass read back"); !e) return e.error();
        if (frame.debug == DebugView::Depth) detail::unpack_depth_image(image);
        m.stats.culled_nodes = s.culled_nodes;
        return image;
    }
    if (auto sp = m.shadows.render(s.shadows, m.scene->mesh, draw); !sp) return sp.error();
    m.stats.shadow_passes = s.shadows.passes.size();
    m.stats.shadow_draws = m.shadows.draws();
    m.stats.draws = 0;  // the stats count the main pass

    if (auto t = m.target(frame.width, frame.height, GL_SRGB8_ALPHA8); !t) return t.error();
    glViewport(0, 0, static_cast<GLsizei>(frame.width), static_cast<GLsizei>(frame.height));
    glClearColor(0, 0, 0, 1);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_BLEND);
    if (frame.background) {
        ShaderSource bg = background_shader();
        if (!m.background.id()) {
            auto p = Program::build(bg);
            if (!p) return p.error();
            m.background = std::move(*p);
        }
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glUseProgram(m.background.id());
        const Mat4 inv = inverse(view_proj);
        glUniformMatrix4fv(m.background.uniform("u_inverse_view_proj"), 1, GL_FALSE, inv.data());
        glActiveTexture(GL_TEXTURE0 + kUnitEnv);
        glBindTexture(GL_TEXTURE_CUBE_MAP, m.gpu.env_cube);
        glUniform1i(m.background.uniform("u_env"), kUnitEnv);
        // The cube's texels times the venv radiance scale are radiance.
        glUniform1f(m.background.uniform("u_exposure"), frame.exposure * m.scene->environment.radiance_scale);
        glUniform1i(m.background.uniform("u_tonemap"), frame.tonemap ? 1 : 0);
        glBindVertexArray(0);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);

    Program* program = nullptr;
    for (const Command& c : s.commands) {
        switch (c.op) {
            case Op::SetPipeline: {
                auto p = m.pbr(c.variant_bits, s.features);
                if (!p) return p.error();
                program = *p;
                glUseProgram(program->id());
                glUniformMatrix4fv(program->uniform("u_view_proj"), 1, GL_FALSE, view_proj.data());
                glUniform3f(program->uniform("u_camera_pos"), eye.x, eye.y, eye.z);
                glUniform1f(program->uniform("u_exposure"), frame.exposure);
                glUniform1i(program->uniform("u_tonemap"), frame.tonemap ? 1 : 0);
                if (s.features.fog) {
                    const Fog& fog = frame.fog;
                    glUniform1i(program->uniform("u_fog_mode"), static_cast<GLint>(fog.mode));
                    glUniform3f(program->uniform("u_fog_color"), fog.color.x, fog.color.y, fog.color.z);
                    glUniform3f(program->uniform("u_fog_params"), fog.near, fog.far, fog.density);
                }
                ++m.stats.programs;
                break;
            }
            case Op::SetLights: m.set_lights(*program, s.lights); break;
            case Op::BindIbl: m.bind_ibl(*program, s, forward); break;
            case Op::DrawPbr:
            case Op::DrawPbrInstanced: {
                const vmesh::Submesh& sub = m.scene->mesh.submeshes[c.submesh];
                m.set_material(*program, sub);
                m.set_morph(*program, sub, frame);
                m.set_default_attributes(sub);
                m.set_stream_decode(*program, sub);
                m.draw_elements(c);
                break;
            }
        }
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    if (auto e = detail::check_gl("main pass"); !e) return e.error();
    m.stats.culled_nodes = s.culled_nodes;
    Image image = read_back(frame.width, frame.height);
    if (auto e = detail::check_gl("read back"); !e) return e.error();
    return image;
}

Result<int> Renderer::pick(const FrameOptions& frame, std::uint32_t x, std::uint32_t y) {
    Impl& m = *impl_;
    if (x >= frame.width || y >= frame.height)
        return make_error("BadOption", "the pick pixel lies outside the frame", diag::ExitCode::CommandLine);
    FrameOptions f = frame;
    if (auto ok = check_frame(f, true); !ok) return ok.error();
    m.context->make_current();
    const Stream s = stream(f);
    const float aspect = static_cast<float>(f.width) / static_cast<float>(f.height);
    const Mat4 view_proj = multiply(projection_matrix(f.camera, aspect), view_matrix(f.camera));
    if (auto t = m.target(f.width, f.height, GL_RGBA8); !t) return t.error();
    glViewport(0, 0, static_cast<GLsizei>(f.width), static_cast<GLsizei>(f.height));
    glClearColor(0, 0, 0, 0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    for (const Command& c : s.commands) {
        if (c.op != Op::DrawPbr && c.op != Op::DrawPbrInstanced) continue;
        const vmesh::Submesh& sub = m.scene->mesh.submeshes[c.submesh];
        const std::uint32_t key = sub.variant_bits & detail::kGeometryBits;
        auto p = m.get(m.pick_programs, key, pick_shader(key));
        if (!p) return p.error();
        glUseProgram((*p)->id());
        glUniformMatrix4fv((*p)->uniform("u_view_proj"), 1, GL_FALSE, view_proj.data());
        glUniform1i((*p)->uniform("u_pick_id"), static_cast<GLint>(c.node) + 1);
        m.set_morph(**p, sub, f);
        m.set_default_attributes(sub);
        m.set_stream_decode(**p, sub);
        m.draw_elements(c);
    }
    std::uint8_t px[4] = {};
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(static_cast<GLint>(x), static_cast<GLint>(f.height - 1 - y), 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    if (auto e = detail::check_gl("pick pass"); !e) return e.error();
    const int id = px[0] | (px[1] << 8) | (px[2] << 16);
    return id - 1;
}

FrameStats Renderer::last_stats() const {
    return impl_->stats;
}
GpuBytes Renderer::gpu_bytes() const {
    return impl_->gpu.bytes;
}
std::string Renderer::gl_renderer() const {
    return impl_->context->renderer();
}

}  // namespace verve::runtime
