#include "gl_scene.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <sstream>

#include "verve/formats/dfg.h"
#include "verve/formats/half.h"
#include "verve/formats/vmesh_geometry.h"
#include "verve/runtime/dfg.h"
#include "verve/runtime/shader_variant.h"

namespace verve::runtime::detail {

namespace {

std::uint16_t half(float v) {
    return fmt::float_to_half(std::clamp(v, -fmt::kHalfMax, fmt::kHalfMax));
}

void set_sampling(GLenum target, GLint min_filter, GLint mag_filter, GLint wrap_s, GLint wrap_t) {
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, min_filter);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, mag_filter);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, wrap_s);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, wrap_t);
}

GLuint upload_texture(const vmesh::Texture& t, std::size_t& bytes) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // sRGB maps through SRGB8_ALPHA8, so the sampler returns linear values (no pow in the shader).
    const GLenum internal = t.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    for (std::size_t l = 0; l < t.mips.size(); ++l) {
        const auto w = static_cast<GLsizei>(std::max(1u, t.width >> l));
        const auto h = static_cast<GLsizei>(std::max(1u, t.height >> l));
        glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(l), static_cast<GLint>(internal), w, h, 0, GL_RGBA,
                     GL_UNSIGNED_BYTE, t.mips[l].data());
        bytes += std::size_t{4} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(t.mips.size()) - 1);
    set_sampling(GL_TEXTURE_2D, static_cast<GLint>(t.sampler.min_filter), static_cast<GLint>(t.sampler.mag_filter),
                 static_cast<GLint>(t.sampler.wrap_s), static_cast<GLint>(t.sampler.wrap_t));
    return id;
}

GLuint make_sampler(const vmesh::Sampler& s) {
    GLuint id = 0;
    glGenSamplers(1, &id);
    glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(s.min_filter));
    glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(s.mag_filter));
    glSamplerParameteri(id, GL_TEXTURE_WRAP_S, static_cast<GLint>(s.wrap_s));
    glSamplerParameteri(id, GL_TEXTURE_WRAP_T, static_cast<GLint>(s.wrap_t));
    return id;
}

// The texture records' GL textures and samplers: a record that shares an earlier one's data
// (vmesh 1.2, shares_data_of; the reader checks it is earlier) and its colour space gets that
// record's texture instead of an upload of its own, and each distinct sampler is one object.
void upload_textures(const vmesh::Mesh& mesh, GpuScene& gpu) {
    std::map<std::array<std::uint32_t, 4>, GLuint> samplers;
    for (std::size_t i = 0; i < mesh.textures.size(); ++i) {
        const vmesh::Texture& t = mesh.textures[i];
        const std::int32_t owner = t.shares_data_of;
        if (owner >= 0 && static_cast<std::size_t>(owner) < i &&
            mesh.textures[static_cast<std::size_t>(owner)].srgb == t.srgb) {
            gpu.textures.push_back(gpu.textures[static_cast<std::size_t>(owner)]);
        } else {
            gpu.textures.push_back(upload_texture(t, gpu.bytes.textures));
            gpu.owned_textures.push_back(gpu.textures.back());
        }
        const std::array<std::uint32_t, 4> key{t.sampler.min_filter, t.sampler.mag_filter, t.sampler.wrap_s,
                                               t.sampler.wrap_t};
        auto it = samplers.find(key);
        if (it == samplers.end()) {
            it = samplers.emplace(key, make_sampler(t.sampler)).first;
            gpu.owned_samplers.push_back(it->second);
        }
        gpu.samplers.push_back(it->second);
    }
}

// The morph atlas as an integer texture (gl_scene.h): the coded atlas's codes as RGBA16I (8 bytes
// a texel against the decoded RGBA32F's 16), the raw encodings' texels as stored, reinterpreted.
void upload_morph_atlas(const vmesh::MorphAtlas& morph, GpuScene& gpu) {
    glGenTextures(1, &gpu.morph_atlas);
    glBindTexture(GL_TEXTURE_2D, gpu.morph_atlas);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const auto w = static_cast<GLsizei>(morph.width), h = static_cast<GLsizei>(morph.height);
    const std::size_t texels = std::size_t{morph.width} * morph.height;
    gpu.morph_encoding = morph.encoding;
    if (morph.encoding == vmesh::MorphEncoding::Int16Meshopt) {
        // The codes of the morphed submeshes' texels from texel 0 (x, y, z; A = 0), zero after.
        std::vector<std::int16_t> rgba(texels * 4, 0);
        for (std::size_t i = 0; i < morph.codes.size() / 3 && i < texels; ++i)
            for (std::size_t c = 0; c < 3; ++c) rgba[4 * i + c] = morph.codes[3 * i + c];
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16I, w, h, 0, GL_RGBA_INTEGER, GL_SHORT, rgba.data());
        gpu.bytes.morph_atlas = texels * 8;
    } else {
        const bool half_texels = morph.encoding == vmesh::MorphEncoding::Rgba16f;
        glTexImage2D(GL_TEXTURE_2D, 0, half_texels ? GL_RGBA16I : GL_RGBA32I, w, h, 0, GL_RGBA_INTEGER,
                     half_texels ? GL_SHORT : GL_INT, morph.texels.data());
        gpu.bytes.morph_atlas = texels * (half_texels ? 8 : 16);
    }
    // Integer textures are only complete with NEAREST filters (texelFetch ignores them otherwise).
    set_sampling(GL_TEXTURE_2D, GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
}

GLuint upload_rgba16f(std::uint32_t width, std::uint32_t height, const std::vector<std::uint16_t>& texels,
                      GLint filter) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, static_cast<GLsizei>(width), static_cast<GLsizei>(height), 0, GL_RGBA,
                 GL_HALF_FLOAT, texels.data());
    set_sampling(GL_TEXTURE_2D, filter, filter, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
    return id;
}

GLuint upload_rgba32f(std::uint32_t width, std::uint32_t height, const float* texels, GLint filter) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, static_cast<GLsizei>(width), static_cast<GLsizei>(height), 0, GL_RGBA,
                 GL_FLOAT, texels);
    set_sampling(GL_TEXTURE_2D, filter, filter, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
    return id;
}

// GL_OES_texture_float_linear (WebGL2 has the same extension): float32 textures may be filtered.
bool has_float_linear() {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
        const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
        if (e && std::strcmp(e, "GL_OES_texture_float_linear") == 0) return true;
    }
    return false;
}

// How a stored stream feeds its attribute (docs/formats/vmesh.md, "Compact geometry"): quantized
// streams are uploaded as they are, as normalized integers, and decoded by the vertex shader.
struct AttributeLayout {
    GLint size;
    GLenum type;
    GLboolean normalized;
};
AttributeLayout attribute_layout(vmesh::Attribute a, vmesh::StreamFormat f) {
    using vmesh::Attribute;
    using vmesh::StreamFormat;
    switch (f) {
        case StreamFormat::Float32:
            return {static_cast<GLint>(vmesh::kAttributeComponents[static_cast<std::size_t>(a)]), GL_FLOAT, GL_FALSE};
        case StreamFormat::Unorm16:
            return {a == Attribute::Position ? 3 : a == Attribute::Color ? 4 : 2, GL_UNSIGNED_SHORT, GL_TRUE};
        case StreamFormat::Unorm8: return {4, GL_UNSIGNED_BYTE, GL_TRUE};
        case StreamFormat::Oct8: return {a == Attribute::Tangent ? 3 : 2, GL_BYTE, GL_TRUE};
        case StreamFormat::Oct16: return {a == Attribute::Tangent ? 3 : 2, GL_SHORT, GL_TRUE};
    }
    return {0, GL_FLOAT, GL_FALSE};
}

// The submesh's streams; with `source` (shared geometry, vmesh 1.2: the same stored bytes under
// its own decode uniforms) the source's buffers instead of an upload, for every stream it has.
void upload_streams(const vmesh::Submesh& s, const GpuSubmesh* source, GpuSubmesh& g) {
    for (std::size_t a = 0; a < vmesh::kAttributeCount; ++a) {
        const std::vector<float>& stream = s.attributes[a];
        const auto loc = static_cast<GLuint>(a);  // kLocPosition.. kLocColor follow vmesh's order
        if (stream.empty()) {
            glDisableVertexAttribArray(loc);
            continue;
        }
        const auto attribute = static_cast<vmesh::Attribute>(a);
        const vmesh::StreamFormat format = s.geometry.formats[a];
        if (source && source->vbo[a]) {
            g.vbo[a] = source->vbo[a];
            glBindBuffer(GL_ARRAY_BUFFER, g.vbo[a]);
        } else {
            const bool packed = format != vmesh::StreamFormat::Float32;
            const void* data = packed ? static_cast<const void*>(s.geometry.packed[a].data()) : stream.data();
            const std::size_t bytes = packed ? s.geometry.packed[a].size() : stream.size() * sizeof(float);
            glGenBuffers(1, &g.vbo[a]);
            glBindBuffer(GL_ARRAY_BUFFER, g.vbo[a]);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
            g.vertex_bytes += bytes;
        }
        const AttributeLayout layout = attribute_layout(attribute, format);
        glEnableVertexAttribArray(loc);
        glVertexAttribPointer(loc, layout.size, layout.type, layout.normalized,
                              static_cast<GLsizei>(vmesh::stream_stride(attribute, format)), nullptr);
    }
}

void upload_submesh(const vmesh::Submesh& s, const vmesh::Mesh& mesh, GLuint instance_buffer, const GpuSubmesh* source,
                    GpuSubmesh& g, GpuBytes& bytes) {
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    upload_streams(s, source, g);
    bytes.vertex += g.vertex_bytes;
    g.has_normals = !s.attributes[static_cast<std::size_t>(vmesh::Attribute::Normal)].empty();
    const vmesh::Node& node = mesh.nodes[s.node];
    if (node.instance_count > 0) {
        glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
        for (GLuint c = 0; c < 4; ++c) {
            const std::size_t offset = std::size_t{node.first_instance} * vmesh::kInstanceStride + c * 16;
            glEnableVertexAttribArray(kLocInstance0 + c);
            glVertexAttribPointer(kLocInstance0 + c, 4, GL_FLOAT, GL_FALSE, vmesh::kInstanceStride,
                                  reinterpret_cast<const void*>(offset));
            glVertexAttribDivisor(kLocInstance0 + c, 1);
        }
    }
    if (source) {  // the source's indices (the reader checks that their count and size are equal)
        g.ibo = source->ibo;
        g.index_type = source->index_type;
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
        glBindVertexArray(0);
        return;
    }
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    if (s.index_type == vmesh::IndexType::U16) {
        std::vector<std::uint16_t> small(s.indices.begin(), s.indices.end());
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(small.size() * 2), small.data(), GL_STATIC_DRAW);
        g.index_type = GL_UNSIGNED_SHORT;
        bytes.index += small.size() * 2;
    } else {
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.indices.size() * 4), s.indices.data(),
                     GL_STATIC_DRAW);
        g.index_type = GL_UNSIGNED_INT;
        bytes.index += s.indices.size() * 4;
    }
    glBindVertexArray(0);
}

}  // namespace

Result<void> check_gl(const char* where) {
    std::ostringstream codes;
    bool any = false;
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
        codes << (any ? ", " : "") << "0x" << std::hex << e;
        any = true;
    }
    if (any) return make_error("GlError", std::string(where) + ": glGetError " + codes.str(), diag::ExitCode::Internal);
    return {};
}

GpuScene::~GpuScene() {
    for (GpuSubmesh& s : submeshes) {
        glDeleteVertexArrays(1, &s.vao);
        const GpuSubmesh* source = s.buffers_of >= 0 ? &submeshes[static_cast<std::size_t>(s.buffers_of)] : nullptr;
        for (std::size_t a = 0; a < s.vbo.size(); ++a)
            if (s.vbo[a] && (!source || source->vbo[a] != s.vbo[a])) glDeleteBuffers(1, &s.vbo[a]);
        if (!source) glDeleteBuffers(1, &s.ibo);
    }
    if (!owned_textures.empty()) glDeleteTextures(static_cast<GLsizei>(owned_textures.size()), owned_textures.data());
    if (!owned_samplers.empty()) glDeleteSamplers(static_cast<GLsizei>(owned_samplers.size()), owned_samplers.data());
    for (GLuint t : {white, morph_atlas, env_cube, dfg, ltc1, ltc2})
        if (t) glDeleteTextures(1, &t);
    if (instance_buffer) glDeleteBuffers(1, &instance_buffer);
}

Result<void> upload_scene(const Scene& scene, GpuScene& gpu) {
    const vmesh::Mesh& mesh = scene.mesh;
    if (!mesh.instances.empty()) {
        // The 80-byte records exactly as the INST chunk stores them.
        std::vector<std::uint8_t> bytes(mesh.instances.size() * vmesh::kInstanceStride, 0);
        for (std::size_t i = 0; i < mesh.instances.size(); ++i) {
            std::uint8_t* r = &bytes[i * vmesh::kInstanceStride];
            std::memcpy(r, mesh.instances[i].world.data(), 64);
            std::memcpy(r + 64, &mesh.instances[i].source_node, 4);
            std::memcpy(r + 68, &mesh.instances[i].flags, 4);
        }
        glGenBuffers(1, &gpu.instance_buffer);
        glBindBuffer(GL_ARRAY_BUFFER, gpu.instance_buffer);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
        gpu.bytes.instances = bytes.size();
    }
    gpu.submeshes.resize(mesh.submeshes.size());
    for (std::size_t s = 0; s < mesh.submeshes.size(); ++s) {
        // Shared geometry (vmesh 1.2): the reader checks that the source is earlier and its own.
        const std::int32_t from = mesh.submeshes[s].geometry_source;
        const GpuSubmesh* source =
            from >= 0 && static_cast<std::size_t>(from) < s ? &gpu.submeshes[static_cast<std::size_t>(from)] : nullptr;
        upload_submesh(mesh.submeshes[s], mesh, gpu.instance_buffer, source, gpu.submeshes[s], gpu.bytes);
        if (source) gpu.submeshes[s].buffers_of = from;
    }

    upload_textures(mesh, gpu);
    {
        const std::uint8_t white[4] = {255, 255, 255, 255};
        glGenTextures(1, &gpu.white);
        glBindTexture(GL_TEXTURE_2D, gpu.white);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
        set_sampling(GL_TEXTURE_2D, GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
    }

    if (mesh.morph.width > 0) upload_morph_atlas(mesh.morph, gpu);

    const venv::Environment& env = scene.environment;
    glGenTextures(1, &gpu.env_cube);
    glBindTexture(GL_TEXTURE_CUBE_MAP, gpu.env_cube);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (std::size_t l = 0; l < env.levels.size(); ++l) {
        const venv::Level& level = env.levels[l];
        const std::size_t face = std::size_t{level.size} * level.size * 4;
        for (std::size_t f = 0; f < venv::kFaceCount; ++f)
            glTexImage2D(static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), static_cast<GLint>(l), GL_RGBA16F,
                         static_cast<GLsizei>(level.size), static_cast<GLsizei>(level.size), 0, GL_RGBA, GL_HALF_FLOAT,
                         level.texels.data() + f * face);
    }
    gpu.env_levels = static_cast<std::uint32_t>(env.levels.size());
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(env.levels.size()) - 1);
    set_sampling(GL_TEXTURE_CUBE_MAP, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);

    // DFG: RG16F; the venv's table when it is the one formats/dfg.h defines (venv 1.2), else that
    // table integrated here: 1.0 and 1.1 files carry a Smith-Schlick table, which would make the
    // IBL specular depend on whether and by which version the file was written.
    {
        const bool stored = env.dfg.size > 0 && env.dfg_geometry == venv::DfgGeometry::HeightCorrelatedSmith;
        std::uint32_t size = stored ? env.dfg.size : 0;
        std::vector<std::uint16_t> rg = stored ? env.dfg.texels : std::vector<std::uint16_t>{};
        if (size == 0) {  // the table gen_demo_hdr would have stored (formats/dfg.h)
            size = dfg::kTableSize;
            for (const auto& e : make_dfg_table(size, dfg::kTableSamples)) {
                rg.push_back(half(e[0]));
                rg.push_back(half(e[1]));
            }
        }
        glGenTextures(1, &gpu.dfg);
        glBindTexture(GL_TEXTURE_2D, gpu.dfg);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RG16F, static_cast<GLsizei>(size), static_cast<GLsizei>(size), 0, GL_RG,
                     GL_HALF_FLOAT, rg.data());
        set_sampling(GL_TEXTURE_2D, GL_LINEAR, GL_LINEAR, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
    }

    if (scene.ltc && scene.ltc->encoding == ltc::Encoding::Float32 && has_float_linear()) {
        // float32 as stored: RGBA16F would cost the low-roughness lobes their precision, whose
        // matrix entries need a relative precision finer than alpha (docs/ltc.md, half storage).
        const ltc::Tables& t = *scene.ltc;
        static_assert(sizeof(t.ltc1[0]) == 4 * sizeof(float));
        gpu.ltc1 = upload_rgba32f(t.size, t.size, t.ltc1.data()->data(), GL_LINEAR);
        gpu.ltc2 = upload_rgba32f(t.size, t.size, t.ltc2.data()->data(), GL_LINEAR);
        gpu.ltc_size = t.size;
    } else if (scene.ltc) {
        // RGBA16F: float32 textures are not filterable without OES_texture_float_linear.
        const ltc::Tables& t = *scene.ltc;
        std::vector<std::uint16_t> a, b;
        for (std::size_t i = 0; i < t.ltc1.size(); ++i)
            for (int c = 0; c < 4; ++c) {
                a.push_back(half(t.ltc1[i][static_cast<std::size_t>(c)]));
                b.push_back(half(t.ltc2[i][static_cast<std::size_t>(c)]));
            }
        gpu.ltc1 = upload_rgba16f(t.size, t.size, a, GL_LINEAR);
        gpu.ltc2 = upload_rgba16f(t.size, t.size, b, GL_LINEAR);
        gpu.ltc_size = t.size;
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    return check_gl("uploading the scene");
}

}  // namespace verve::runtime::detail
