// Private: the GPU copy of a scene (buffers, vertex arrays, textures, environment, tables).
#pragma once

#include <GLES3/gl3.h>

#include <array>
#include <vector>

#include "verve/runtime/error.h"
#include "verve/runtime/scene.h"

namespace verve::runtime::detail {

// The variant bits that change a program's vertex stage (instanced, morphed): the geometry-only
// passes (shadows, prepass) key their programs on these alone.
constexpr std::uint32_t kGeometryBits = vmesh::kVariantInstanced | vmesh::kVariantMorph;

struct GpuSubmesh {
    GLuint vao = 0;
    std::array<GLuint, vmesh::kAttributeCount> vbo{};
    GLuint ibo = 0;
    GLenum index_type = GL_UNSIGNED_INT;
    bool has_normals = false;
    std::size_t vertex_bytes = 0;  // GPU bytes of the vertex streams, as uploaded
};

struct GpuScene {
    std::vector<GpuSubmesh> submeshes;
    std::vector<GLuint> textures;  // one per vmesh texture
    GLuint white = 0;              // 1x1 white RGBA8: the map of an absent slot
    GLuint instance_buffer = 0;
    GLuint morph_atlas = 0;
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
