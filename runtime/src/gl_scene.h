// Private: the GPU copy of a scene (buffers, vertex arrays, textures, environment, tables).
#pragma once

#include <GLES3/gl3.h>

#include <array>
#include <vector>

#include "verve/runtime/error.h"
#include "verve/runtime/renderer.h"
#include "verve/runtime/scene.h"

namespace verve::runtime::detail {

// The variant bits that change a program's vertex stage (instanced, morphed): the geometry-only
// passes (shadows, prepass) key their programs on these alone.
constexpr std::uint32_t kGeometryBits = vmesh::kVariantInstanced | vmesh::kVariantMorph;

struct GpuSubmesh {
    GLuint vao = 0;  // its own (instance columns are the node's), over its own or a shared source's buffers
    std::array<GLuint, vmesh::kAttributeCount> vbo{};
    GLuint ibo = 0;
    GLenum index_type = GL_UNSIGNED_INT;
    bool has_normals = false;
    // A 1.2 submesh that uses an earlier one's stored geometry (geometry_source): that submesh's
    // index, whose vbo and ibo it holds, uploaded once and deleted by their owner; else -1.
    std::int32_t buffers_of = -1;
    std::size_t vertex_bytes = 0;  // GPU bytes of the vertex streams this submesh uploaded (0 when shared)
};

struct GpuScene {
    std::vector<GpuSubmesh> submeshes;
    // Per vmesh texture, the GL texture of its levels: textures sharing data (vmesh 1.2) hold
    // their owner's, uploaded once. Each record samples through its own sampler object
    // (samplers, one per distinct Sampler), so shared levels keep each record's filter and wrap.
    std::vector<GLuint> textures;
    std::vector<GLuint> samplers;        // per vmesh texture
    std::vector<GLuint> owned_textures;  // each distinct GL texture of `textures` once (deleted here)
    std::vector<GLuint> owned_samplers;
    GLuint white = 0;  // 1x1 white RGBA8: the map of an absent slot
    GLuint instance_buffer = 0;
    // An integer texture whatever the file's encoding (one sampler type for every program):
    // int16-meshopt as RGBA16I codes (the steps are uniforms), rgba16f as RGBA16I holding the
    // half bits, rgba32f as RGBA32I holding the float bits; vertex.vert.glsl's morph_delta.
    GLuint morph_atlas = 0;
    vmesh::MorphEncoding morph_encoding = vmesh::MorphEncoding::Rgba16f;
    GpuBytes bytes;  // what the scene's upload holds in GPU memory
    GLuint env_cube = 0;
    std::uint32_t env_levels = 0;
    GLuint dfg = 0;
    GLuint ltc1 = 0, ltc2 = 0;
    std::uint32_t ltc_size = 0;

    GpuScene() = default;
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;
    ~GpuScene();
};

// Uploads everything the scene has. The DFG table is the venv's when it stores one, otherwise
// made here: the same table (formats/dfg.h, kTableSize^2 at kTableSamples). LTC tables only
// when scene.ltc is set. Errors: GlError.
Result<void> upload_scene(const Scene& scene, GpuScene& gpu);

// "GlError" with the pending glGetError codes, or ok.
Result<void> check_gl(const char* where);

}  // namespace verve::runtime::detail
