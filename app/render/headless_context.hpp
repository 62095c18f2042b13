#pragma once
// The headless context provider of this executable (DESIGN.md "Rendering"): haptoscope-render has an
// OSMesa context (osmesa_context.cpp), haptoscope-render-egl an EGL surfaceless-platform pbuffer
// (egl_context.cpp). The frame code is the same; the default framebuffer is width x height RGBA.

#include <memory>

#include "core/common/result.hpp"

namespace haptoscope::app {

class HeadlessContext {
 public:
  virtual ~HeadlessContext() = default;
};

// A GL 3.3 core context, current on this thread, with a width x height default framebuffer.
[[nodiscard]] Result<std::unique_ptr<HeadlessContext>> create_headless_context(int width, int height);

// "osmesa" or "egl": this executable's provider (`--gl NAME`).
[[nodiscard]] const char* headless_provider();

}  // namespace haptoscope::app

// The provider's GL entry points, for GLEW (gl_overrides.cpp forwards glXGetProcAddressARB here).
extern "C" void (*haptoscope_headless_proc_address(const char* name))();
