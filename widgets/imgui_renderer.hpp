#pragma once
// Dear ImGui setup and its OpenGL3 renderer, shared by every context provider (GLFW, OSMesa, EGL).
// Order: create_imgui_context() -> the provider's platform backend (GLFW) if any -> init_gl_renderer()
// with the GL 3.3 core context current. Per frame: [platform NewFrame] -> begin_imgui_frame() ->
// draw_viewer_frame() -> end_imgui_frame().

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "widgets/covered_backgrounds.hpp"

namespace haptoscope::widgets {

struct ImGuiOptions {
  float scale = 1.0f;    // fonts and sizes (export at 2x, 4x)
  std::string ini_path;  // window layout file; empty: none (headless)
};

void create_imgui_context(const ImGuiOptions& options);
void destroy_imgui_context();
// GLEW (the provider's context must be current) and the ImGui OpenGL3 renderer.
[[nodiscard]] Status init_gl_renderer();
void shutdown_gl_renderer();
void begin_imgui_frame();
// Renders the frame into the default framebuffer; window backgrounds that would only repaint the clear
// colour are left out (an identical image, fewer shaded fragments on llvmpipe) unless told not to or
// HAPTOSCOPE_ALL_BACKGROUNDS is set in the environment (for A/B runs and the identity test).
CoveredBackgrounds end_imgui_frame(int framebuffer_width, int framebuffer_height,
                                   bool skip_covered_backgrounds = true);
// The default framebuffer as RGBA rows, top row first.
[[nodiscard]] std::vector<std::uint8_t> read_framebuffer_rgba(int width, int height);

}  // namespace haptoscope::widgets
