#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/render/headless_context.hpp"

// The EGL provider of haptoscope-render-egl (issue 5 §1: EGL as an alternative to OSMesa): Mesa's
// surfaceless platform (no display, no GPU needed: llvmpipe), a GL 3.3 core context and a pbuffer
// surface as the default framebuffer.

namespace haptoscope::app {

namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("render (--gl egl): ") + what + " (EGL error " + code + ")";
}

class EglContext : public HeadlessContext {
 public:
  ~EglContext() override {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglTerminate(display_);
  }

  Status open(int width, int height) {
    const auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return Error{egl_error("no eglGetPlatformDisplayEXT")};
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      return Error{egl_error("cannot open Mesa's surfaceless platform (is libegl-mesa0 installed?)")};
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                        EGL_PBUFFER_BIT,
                                        EGL_RED_SIZE,
                                        8,
                                        EGL_GREEN_SIZE,
                                        8,
                                        EGL_BLUE_SIZE,
                                        8,
                                        EGL_ALPHA_SIZE,
                                        8,
                                        EGL_DEPTH_SIZE,
                                        24,
                                        EGL_STENCIL_SIZE,
                                        8,
                                        EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &configs) || configs < 1)
      return Error{egl_error("no RGBA8 pbuffer config with depth and stencil")};
    if (!eglBindAPI(EGL_OPENGL_API)) return Error{egl_error("cannot bind the OpenGL API")};
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) return Error{egl_error("cannot create an OpenGL 3.3 core context")};
    const EGLint surface_attributes[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    surface_ = eglCreatePbufferSurface(display_, config, surface_attributes);
    if (surface_ == EGL_NO_SURFACE)
      return Error{egl_error(
          ("cannot create a " + std::to_string(width) + "x" + std::to_string(height) + " pbuffer").c_str())};
    if (!eglMakeCurrent(display_, surface_, surface_, context_))
      return Error{egl_error("cannot make the context current")};
    return ok_status();
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

Result<std::unique_ptr<HeadlessContext>> create_headless_context(int width, int height) {
  auto context = std::make_unique<EglContext>();
  if (Status s = context->open(width, height); !s) return s.error();
  return std::unique_ptr<HeadlessContext>(std::move(context));
}

const char* headless_provider() { return "egl"; }

}  // namespace haptoscope::app

// No GLX here: eglGetProcAddress would hand out a stub for any "glX..." name, and GLEW would call
// glXGetCurrentDisplay through it; without it GLEW skips GLX (GLEW_ERROR_NO_GLX_DISPLAY, accepted).
extern "C" void (*haptoscope_headless_proc_address(const char* name))() {
  if (std::strncmp(name, "glX", 3) == 0) return nullptr;
  return eglGetProcAddress(name);
}
