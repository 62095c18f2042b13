#include "app/render/osmesa_context.hpp"

#include <GL/osmesa.h>

#include <string>

namespace haptoscope::app {

Result<std::unique_ptr<OsMesaContext>> OsMesaContext::create(int width, int height) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!ctx) return Error{"render: OSMesa cannot create an OpenGL 3.3 core context"};
  std::unique_ptr<OsMesaContext> result(new OsMesaContext());
  result->context_ = ctx;
  result->width_ = width;
  result->height_ = height;
  result->buffer_.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(ctx, result->buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    return Error{"render: OSMesa cannot make the " + std::to_string(width) + "x" + std::to_string(height) +
                 " context current"};
  return result;
}

OsMesaContext::~OsMesaContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

Result<std::unique_ptr<HeadlessContext>> create_headless_context(int width, int height) {
  auto context = OsMesaContext::create(width, height);
  if (!context) return context.error();
  return std::unique_ptr<HeadlessContext>(std::move(*context));
}

const char* headless_provider() { return "osmesa"; }

}  // namespace haptoscope::app

extern "C" void (*haptoscope_headless_proc_address(const char* name))() { return OSMesaGetProcAddress(name); }
