#include "verve/runtime/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <sstream>

namespace verve::runtime {

namespace {

std::string egl_error_text() {
    std::ostringstream s;
    s << "EGL error 0x" << std::hex << eglGetError();
    return s.str();
}

}  // namespace

Result<std::unique_ptr<GlContext>> GlContext::create() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client || std::string_view(client).find("EGL_MESA_platform_surfaceless") == std::string_view::npos)
        return make_error("EglUnavailable", "EGL has no EGL_MESA_platform_surfaceless (install libegl-mesa0)",
                          diag::ExitCode::Internal);
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display)
        return make_error("EglUnavailable", "eglGetPlatformDisplayEXT is missing", diag::ExitCode::Internal);
    EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
        return make_error("EglUnavailable", "cannot initialise the surfaceless display: " + egl_error_text(),
                          diag::ExitCode::Internal);
    if (!eglBindAPI(EGL_OPENGL_ES_API))
        return make_error("GlContext", "eglBindAPI(EGL_OPENGL_ES_API): " + egl_error_text(), diag::ExitCode::Internal);
    // ES 3.0 exactly: the WebGL2 level. Mesa may give a higher compatible version; we use only 3.0.
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
    EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) {
        const std::string why = egl_error_text();
        eglTerminate(display);
        return make_error("GlContext", "cannot create an OpenGL ES 3.0 context: " + why, diag::ExitCode::Internal);
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        const std::string why = egl_error_text();
        eglDestroyContext(display, context);
        eglTerminate(display);
        return make_error("GlContext", "eglMakeCurrent without a surface: " + why, diag::ExitCode::Internal);
    }
    std::unique_ptr<GlContext> ctx(new GlContext());
    ctx->display_ = display;
    ctx->context_ = context;
    return ctx;
}

GlContext::~GlContext() {
    if (!display_) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    // The display is shared by every context of the process (EGL keeps one per platform):
    // terminating it would invalidate other live contexts, so it stays initialised.
}

void GlContext::make_current() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_); }

std::string GlContext::renderer() const {
    const auto* s = glGetString(GL_RENDERER);
    return s ? reinterpret_cast<const char*>(s) : "";
}

std::string GlContext::version() const {
    const auto* s = glGetString(GL_VERSION);
    return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace verve::runtime
