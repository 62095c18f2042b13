#include "app/glfw_viewer.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <spawn.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>

#include "widgets/export_recipe.hpp"
#include "widgets/figure_recipe.hpp"
#include "widgets/frame_pacing.hpp"
#include "widgets/imgui_renderer.hpp"
#include "widgets/panel.hpp"
#include "widgets/user_config.hpp"
#include "widgets/viewer_frame.hpp"
#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::app {

namespace {

std::string glfw_error;
void on_glfw_error(int code, const char* text) { glfw_error = std::to_string(code) + ": " + text; }

// Ctrl+C in the terminal (SIGINT) or SIGTERM closes the window the normal way, so that the layout
// (imgui.ini) and the recent files are saved as on File > Quit.
volatile std::sig_atomic_t stop_requested = 0;
void on_stop_signal(int) { stop_requested = 1; }

// Input events seen since the last frame (frame pacing, widgets/frame_pacing.hpp). The callbacks are
// installed before ImGui's GLFW backend, which chains them (the cursor, size and refresh ones it does
// not install at all).
bool input_seen = true;
void note_input() { input_seen = true; }
void install_input_callbacks(GLFWwindow* window) {
  glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow*, int, int, int) { note_input(); });
  glfwSetScrollCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetKeyCallback(window, [](GLFWwindow*, int, int, int, int) { note_input(); });
  glfwSetCharCallback(window, [](GLFWwindow*, unsigned int) { note_input(); });
  glfwSetWindowFocusCallback(window, [](GLFWwindow*, int) { note_input(); });
  glfwSetCursorEnterCallback(window, [](GLFWwindow*, int) { note_input(); });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow*, int, int) { note_input(); });
  glfwSetWindowRefreshCallback(window, [](GLFWwindow*) { note_input(); });
}

std::filesystem::path self_directory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

// Ctrl+E: the chosen view (window or panel; PNG, or the plots as PDF/EPS/CSV) as a recipe in
// ./haptoscope-figures/, rendered offscreen by haptoscope-render in a child process (the GUI does not
// wait), so the figure is the one `haptoscope figure RECIPE.json` gives.
void export_figure(widgets::ViewerModel& model, widgets::ViewerUi& ui, GLFWwindow* window,
                   const widgets::ExportChoice& choice) {
  int width = 0, height = 0;
  glfwGetWindowSize(window, &width, &height);
  auto r = widgets::export_recipe(model, ui, choice, width, height);
  if (!r) {
    model.log().error(r.error().message);
    return;
  }
  auto saved = widgets::save_export_recipe(*r, "haptoscope-figures",
                                           std::to_string(static_cast<long long>(std::time(nullptr))));
  if (!saved) {
    model.log().error("export: " + saved.error().message);
    return;
  }
  const std::string recipe = *saved;
  const std::string renderer = (self_directory() / "haptoscope-render").string();
  std::vector<std::string> args = {renderer, "figure", recipe};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, renderer.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    model.log().error("export: cannot run " + renderer);
    return;
  }
  model.log().info("export: rendering " +
                   std::filesystem::path(recipe).replace_extension("." + r->output).string() +
                   " offscreen (recipe " + recipe + ")");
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

  widgets::create_imgui_context({1.0f, widgets::user_config_file("imgui.ini")});
  install_input_callbacks(window);  // before the backend: it chains them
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
    model->set_worker_nice(engine::kWorkerNice);  // after a run's first step, the worker yields to the frames
    model->set_on_publish([] { glfwPostEmptyEvent(); });  // a published step wakes the loop at once
    auto ui = std::make_unique<widgets::ViewerUi>();      // holds GL resources: destroyed before the context
    ui->progressive_scene = true;  // a streaming re-run draws the older contacts with a budget (scene_detail.hpp)
    if (Status s = ui->recent.load(widgets::user_config_file("recent.json")); !s)
      model->log().error("recent files: " + s.error().message + " (kept as " + ui->recent.path +
                         ".bad; starting a new list)");
    if (!options.database_path.empty() && model->open_database(options.database_path))
      (void)ui->recent.note_opened(widgets::RecentKind::database, options.database_path);
    if (!options.session_path.empty() && model->open_session(options.session_path))
      (void)ui->recent.note_opened(widgets::RecentKind::session, options.session_path);
    ui->export_figure = [&](const widgets::ExportChoice& c) { export_figure(*model, *ui, window, c); };
    bool quit = false;
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    int frames_since_input = 0;
    while (!quit && !stop_requested && !glfwWindowShouldClose(window)) {
      // Sleep until input, a published step (set_on_publish) or the pacing timeout (frame_pacing.hpp).
      const double wait =
          widgets::frame_wait_seconds({ui->playing, model->engine_running(), frames_since_input});
      if (wait > 0.0)
        glfwWaitEventsTimeout(wait);
      else
        glfwPollEvents();
      frames_since_input = input_seen ? 0 : frames_since_input + 1;
      input_seen = false;
      ImGui_ImplGlfw_NewFrame();
      widgets::begin_imgui_frame();
      quit = widgets::draw_viewer_frame(*model, *ui).quit;
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      widgets::end_imgui_frame(fb_w, fb_h);
      glfwSwapBuffers(window);
      while (waitpid(-1, nullptr, WNOHANG) > 0) {  // reap finished exports
      }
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
