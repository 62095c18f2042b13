#include "app/glfw_viewer.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "widgets/imgui_renderer.hpp"
#include "widgets/viewer_frame.hpp"
#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::app {

namespace {

std::string glfw_error;
void on_glfw_error(int code, const char* text) { glfw_error = std::to_string(code) + ": " + text; }

// $XDG_CONFIG_HOME/haptoscope/imgui.ini (else ~/.config/haptoscope/imgui.ini); empty if neither is set.
std::string layout_file() {
  std::filesystem::path dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
    dir = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = std::filesystem::path(home) / ".config";
  else
    return {};
  dir /= "haptoscope";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return ec ? std::string() : (dir / "imgui.ini").string();
}

}  // namespace

Status run_glfw_viewer(const ViewOptions& options) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) return Error{"view: cannot initialise GLFW (no display?): " + glfw_error};
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Haptoscope", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return Error{"view: cannot open a window with OpenGL 3.3: " + glfw_error};
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  widgets::create_imgui_context({1.0f, layout_file()});
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  if (Status s = widgets::init_gl_renderer(); !s) {
    ImGui_ImplGlfw_Shutdown();
    widgets::destroy_imgui_context();
    glfwDestroyWindow(window);
    glfwTerminate();
    return s;
  }
  {
    auto model = std::make_unique<widgets::ViewerModel>();
    auto ui = std::make_unique<widgets::ViewerUi>();  // holds GL resources: destroyed before the context
    if (!options.database_path.empty()) (void)model->open_database(options.database_path);
    if (!options.session_path.empty()) (void)model->open_session(options.session_path);
    bool quit = false;
    while (!quit && !glfwWindowShouldClose(window)) {
      // Wake at least every 50 ms so that engine results and playback show without input events.
      glfwWaitEventsTimeout(ui->playing || model->engine_running() ? 0.016 : 0.05);
      ImGui_ImplGlfw_NewFrame();
      widgets::begin_imgui_frame();
      quit = widgets::draw_viewer_frame(*model, *ui).quit;
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      widgets::end_imgui_frame(fb_w, fb_h);
      glfwSwapBuffers(window);
    }
    ui.reset();
    model.reset();
  }
  widgets::shutdown_gl_renderer();
  ImGui_ImplGlfw_Shutdown();
  widgets::destroy_imgui_context();
  glfwDestroyWindow(window);
  glfwTerminate();
  return ok_status();
}

}  // namespace haptoscope::app
