// A headless OpenGL ES 3.0 context through EGL on Mesa's surfaceless platform
// (EGL_PLATFORM_SURFACELESS_MESA): llvmpipe where there is no GPU, the GPU's driver where there is
// one. There is no window: everything renders into framebuffer objects.
#pragma once

#include <memory>
#include <string>

#include "verve/runtime/error.h"

namespace verve::runtime {

class GlContext {
  public:
    // Creates the display, an ES 3.0 context (configless, no surface) and makes it current on the
    // calling thread. Errors: EglUnavailable (no surfaceless platform), GlContext (no ES 3.0).
    static Result<std::unique_ptr<GlContext>> create();
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    void make_current();
    std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version() const;   // GL_VERSION

  private:
    GlContext() = default;
    void* display_ = nullptr;
    void* context_ = nullptr;
};

}  // namespace verve::runtime
