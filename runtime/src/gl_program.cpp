#include "gl_program.h"

#include <utility>
#include <vector>

namespace verve::runtime::detail {

namespace {

std::string info_log(GLuint object, bool program) {
    GLint length = 0;
    program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
    program ? glGetProgramInfoLog(object, length, nullptr, log.data())
            : glGetShaderInfoLog(object, length, nullptr, log.data());
    return std::string(log.data());
}

Result<GLuint> compile(GLenum stage, const std::string& text) {
    const GLuint shader = glCreateShader(stage);
    const char* src = text.c_str();
    glShaderSource(shader, 1, &src, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = info_log(shader, false);
        glDeleteShader(shader);
        return make_error("ShaderCompile",
                          std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log,
                          diag::ExitCode::Internal);
    }
    return shader;
}

}  // namespace

Program::~Program() {
    if (id_) glDeleteProgram(id_);
}

Program::Program(Program&& other) noexcept
    : id_(std::exchange(other.id_, 0)), locations_(std::move(other.locations_)) {}

Program& Program::operator=(Program&& other) noexcept {
    if (this != &other) {
        if (id_) glDeleteProgram(id_);
        id_ = std::exchange(other.id_, 0);
        locations_ = std::move(other.locations_);
    }
    return *this;
}

Result<Program> Program::build(const ShaderSource& source) {
    auto vs = compile(GL_VERTEX_SHADER, source.vertex);
    if (!vs) return vs.error();
    auto fs = compile(GL_FRAGMENT_SHADER, source.fragment);
    if (!fs) {
        glDeleteShader(*vs);
        return fs.error();
    }
    Program p;
    p.id_ = glCreateProgram();
    glAttachShader(p.id_, *vs);
    glAttachShader(p.id_, *fs);
    glLinkProgram(p.id_);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = 0;
    glGetProgramiv(p.id_, GL_LINK_STATUS, &ok);
    if (!ok) return make_error("ShaderLink", info_log(p.id_, true), diag::ExitCode::Internal);
    return p;
}

GLint Program::uniform(const char* name) {
    const auto it = locations_.find(name);
    if (it != locations_.end()) return it->second;
    const GLint loc = glGetUniformLocation(id_, name);
    locations_.emplace(name, loc);
    return loc;
}

Result<Program*> cached_program(ProgramCache& cache, std::uint32_t key, const ShaderSource& source) {
    auto it = cache.find(key);
    if (it == cache.end()) {
        auto p = Program::build(source);
        if (!p) return p.error();
        it = cache.emplace(key, std::move(*p)).first;
    }
    return &it->second;
}

}  // namespace verve::runtime::detail
