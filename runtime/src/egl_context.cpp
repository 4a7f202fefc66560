#include "verve/runtime/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstdlib>
#include <sstream>

namespace verve::runtime {

namespace {

std::string egl_error_text() {
    std::ostringstream s;
    s << "EGL error 0x" << std::hex << eglGetError();
    return s.str();
}

// The display: Mesa's surfaceless platform, else (a GPU driver without it, e.g. NVIDIA's EGL)
// the first EGL device through EGL_EXT_platform_device. VERVE_EGL_PLATFORM=device asks for the
// device platform first.
EGLDisplay open_display(std::string& tried) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string_view ext = client ? client : "";
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
        tried = "eglGetPlatformDisplayEXT is missing";
        return EGL_NO_DISPLAY;
    }
    auto surfaceless = [&]() -> EGLDisplay {
        if (ext.find("EGL_MESA_platform_surfaceless") == std::string_view::npos) return EGL_NO_DISPLAY;
        return get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    };
    auto device = [&]() -> EGLDisplay {
        if (ext.find("EGL_EXT_platform_device") == std::string_view::npos) return EGL_NO_DISPLAY;
        auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        EGLDeviceEXT devices[8];
        EGLint count = 0;
        if (!query || !query(8, devices, &count) || count < 1) return EGL_NO_DISPLAY;
        return get_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
    };
    const char* pref = std::getenv("VERVE_EGL_PLATFORM");
    const bool device_first = pref && std::string_view(pref) == "device";
    for (int attempt = 0; attempt < 2; ++attempt) {
        const bool use_device = (attempt == 0) == device_first;
        EGLDisplay d = use_device ? device() : surfaceless();
        EGLint major = 0, minor = 0;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
        tried +=
            std::string(tried.empty() ? "" : "; ") + (use_device ? "device" : "surfaceless") + " platform unavailable";
    }
    tried += " (install libegl-mesa0 for EGL_MESA_platform_surfaceless)";
    return EGL_NO_DISPLAY;
}

}  // namespace

Result<std::unique_ptr<GlContext>> GlContext::create() {
    std::string tried;
    EGLDisplay display = open_display(tried);
    if (display == EGL_NO_DISPLAY) return make_error("EglUnavailable", tried, diag::ExitCode::Internal);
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

void GlContext::make_current() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
}

std::string GlContext::renderer() const {
    const auto* s = glGetString(GL_RENDERER);
    return s ? reinterpret_cast<const char*>(s) : "";
}

std::string GlContext::version() const {
    const auto* s = glGetString(GL_VERSION);
    return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace verve::runtime
