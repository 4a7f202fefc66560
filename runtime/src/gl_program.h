// Private: compiling and linking GLSL ES 3.00 programs, and uniform lookup by name.
#pragma once

#include <GLES3/gl3.h>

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

}  // namespace verve::runtime::detail
