// GL overrides of the headless renderer (DESIGN.md "Rendering"; this executable only). Debian's VTK
// loads its OpenGL entry points through GLEW's GLX path:
// - glewInit: GLEW's GLX part fails without an X display (GLEW_ERROR_NO_GLX_DISPLAY) or reports GLX
//   1.1 only; the GL part has succeeded by then, so both count as success.
// - glXGetProcAddressARB: GLEW looks functions up through it; here they come from the headless
//   provider (OSMesa, or EGL in haptoscope-render-egl: headless_context.hpp).
// GL/osmesa.h stays out of this file (it clashes with GL/glew.h).
#include <GL/glew.h>
#include <dlfcn.h>

extern "C" {

using ProcAddress = void (*)();
ProcAddress haptoscope_headless_proc_address(const char* name);  // headless_context.hpp

ProcAddress glXGetProcAddressARB(const GLubyte* name) {
  return haptoscope_headless_proc_address(reinterpret_cast<const char*>(name));
}

ProcAddress glXGetProcAddress(const GLubyte* name) {
  return haptoscope_headless_proc_address(reinterpret_cast<const char*>(name));
}

GLenum glewInit() {
  using GlewInit = GLenum (*)();
  static const auto real = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return GLEW_ERROR_NO_GL_VERSION;
  const GLenum result = real();
  if (result == GLEW_ERROR_NO_GLX_DISPLAY || result == GLEW_ERROR_GLX_VERSION_11_ONLY) return GLEW_OK;
  return result;
}

}  // extern "C"
