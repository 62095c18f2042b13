#include "widgets/imgui_renderer.hpp"

#include <GL/glew.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace haptoscope::widgets {

namespace {
std::string g_ini_path;  // ImGui keeps the pointer: the string must live as long as the context

constexpr const char* kFontPaths[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
constexpr float kFontPixels = 15.0f;
}  // namespace

void create_imgui_context(const ImGuiOptions& options) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  g_ini_path = options.ini_path;
  io.IniFilename = g_ini_path.empty() ? nullptr : g_ini_path.c_str();
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.Colors[ImGuiCol_WindowBg].w = 1.0f;  // opaque: figures show no window behind another
  style.ScaleAllSizes(options.scale);
  bool loaded = false;
  for (const char* path : kFontPaths) {
    if (!std::filesystem::exists(path)) continue;
    ImFontConfig config;
    config.OversampleH = 2;
    if (io.Fonts->AddFontFromFileTTF(path, kFontPixels * options.scale, &config)) {
      loaded = true;
      break;
    }
  }
  if (!loaded) {
    ImFontConfig config;
    config.SizePixels = 13.0f * options.scale;
    io.Fonts->AddFontDefault(&config);
  }
}

void destroy_imgui_context() { ImGui::DestroyContext(); }

Status init_gl_renderer() {
  glewExperimental = GL_TRUE;  // core profile: glGetString(GL_EXTENSIONS) is gone
  const GLenum glew = glewInit();
  if (glew != GLEW_OK && glew != GLEW_ERROR_NO_GLX_DISPLAY && glew != GLEW_ERROR_GLX_VERSION_11_ONLY)
    return Error{std::string("OpenGL: glewInit failed: ") +
                 reinterpret_cast<const char*>(glewGetErrorString(glew))};
  while (glGetError() != GL_NO_ERROR) {
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    return Error{"OpenGL: the ImGui renderer needs OpenGL 3.3"};
  return ok_status();
}

void shutdown_gl_renderer() { ImGui_ImplOpenGL3_Shutdown(); }

void begin_imgui_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
}

CoveredBackgrounds end_imgui_frame(int framebuffer_width, int framebuffer_height,
                                   bool skip_covered_backgrounds) {
  ImGui::Render();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
  glDisable(GL_SCISSOR_TEST);
  // Cleared to the window background (opaque): what no window covers looks like an empty window, and a
  // background that only repaints this colour is left out (covered_backgrounds.hpp).
  const ImU32 background = ImGui::GetColorU32(ImGuiCol_WindowBg);
  glClearColor(static_cast<float>(background >> IM_COL32_R_SHIFT & 0xFF) / 255.0f,
               static_cast<float>(background >> IM_COL32_G_SHIFT & 0xFF) / 255.0f,
               static_cast<float>(background >> IM_COL32_B_SHIFT & 0xFF) / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ImDrawData* draw_data = ImGui::GetDrawData();
  CoveredBackgrounds skipped;
  static const bool all_backgrounds = std::getenv("HAPTOSCOPE_ALL_BACKGROUNDS") != nullptr;  // A/B, tests
  if (skip_covered_backgrounds && !all_backgrounds)
    skipped = drop_backgrounds_over_clear(*draw_data, background);
  ImGui_ImplOpenGL3_RenderDrawData(draw_data);
  return skipped;
}

std::vector<std::uint8_t> read_framebuffer_rgba(int width, int height) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> top_down(pixels.size());
  for (int y = 0; y < height; ++y)
    std::memcpy(&top_down[static_cast<std::size_t>(y) * row],
                &pixels[static_cast<std::size_t>(height - 1 - y) * row], row);
  return top_down;
}

}  // namespace haptoscope::widgets
