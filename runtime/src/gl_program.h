// Private: compiling and linking GLSL ES 3.00 programs, and uniform lookup by name.
#pragma once

#include <GLES3/gl3.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <unordered_map>

#include "verve/runtime/error.h"
#include "verve/runtime/shader_variant.h"

namespace verve::runtime::detail {

class Program {
  public:
    Program() = default;
    ~Program();
    Program(const Program&) = delete;
    Program& operator=(const Program&) = delete;
    Program(Program&& other) noexcept;
    Program& operator=(Program&& other) noexcept;

    // Errors: ShaderCompile or ShaderLink, with the GLSL info log (exit 4, internal).
    static Result<Program> build(const ShaderSource& source);

    GLuint id() const { return id_; }
    // -1 when the program has no such active uniform (glUniform* ignore -1).
    GLint uniform(const char* name);

  private:
    GLuint id_ = 0;
    std::unordered_map<std::string, GLint> locations_;
};

// The program cached under `key`, built from `source` on first use.
using ProgramCache = std::map<std::uint32_t, Program>;
Result<Program*> cached_program(ProgramCache& cache, std::uint32_t key, const ShaderSource& source);

// Draws one submesh with the bound program: morph state, default attributes, the draw call.
using DrawSubmesh = std::function<void(Program&, std::uint32_t submesh)>;

}  // namespace verve::runtime::detail
