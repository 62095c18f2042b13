#include "app/render/headless_renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "app/render/figure_output.hpp"
#include "app/render/headless_context.hpp"
#include "widgets/export_recipe.hpp"
#include "widgets/imgui_renderer.hpp"
#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"
#include "widgets/png_writer.hpp"
#include "widgets/view_settings.hpp"
#include "widgets/viewer_frame.hpp"
#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::app {

namespace {

// ImGui lays out windows over a few frames (auto-sized items, first-use sizes): draw a few, keep the last.
constexpr int kFrames = 3;

// Key codes of the GLFW backend (letters are ASCII), so that shortcuts work alike in both providers.
void map_keys_like_glfw(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = 258;
  io.KeyMap[ImGuiKey_LeftArrow] = 263;
  io.KeyMap[ImGuiKey_RightArrow] = 262;
  io.KeyMap[ImGuiKey_UpArrow] = 265;
  io.KeyMap[ImGuiKey_DownArrow] = 264;
  io.KeyMap[ImGuiKey_Home] = 268;
  io.KeyMap[ImGuiKey_End] = 269;
  io.KeyMap[ImGuiKey_Space] = 32;
  io.KeyMap[ImGuiKey_Enter] = 257;
  io.KeyMap[ImGuiKey_Escape] = 256;
  io.KeyMap[ImGuiKey_Backspace] = 259;
}

struct HeadlessGui {  // ImGui context and renderer for the lifetime of one render
  HeadlessGui(float scale, const std::string& layout_file) {
    widgets::create_imgui_context({scale, layout_file});
  }
  ~HeadlessGui() {
    if (renderer) widgets::shutdown_gl_renderer();
    widgets::destroy_imgui_context();
  }
  bool renderer = false;
};

// Opens the session or database with the log's echo off: a failure is returned (the caller prints it,
// once: the log would have printed it too); the warnings and errors of a success (e.g. annotations
// read-only) are printed as the log prints them.
Status open_document(widgets::ViewerModel& model, bool session, const std::string& path) {
  const std::size_t from = model.log().lines().size();
  model.log().set_echo(false);
  Status s = session ? model.open_session(path) : model.open_database(path);
  model.log().set_echo(true);
  if (!s) return Error{"render: " + s.error().message};
  const auto& lines = model.log().lines();
  for (std::size_t i = std::min(from, lines.size()); i < lines.size(); ++i)
    widgets::ViewerLog::print(lines[i]);
  return s;
}

}  // namespace

Result<RenderOutcome> render_recipe(RenderRequest request) {
  widgets::FigureRecipe& recipe = request.recipe;
  const std::string& png_path = request.png_path;
  const bool check_hashes = request.check_hashes;
  if (recipe.panel != "window" && !widgets::find_panel(recipe.panel)) {
    std::string names;
    for (const auto& p : widgets::panels()) names += std::string(names.empty() ? "" : ", ") + p.name;
    return Error{"render: unknown panel \"" + recipe.panel + "\" (expected window, " + names + ")"};
  }
  if (recipe.output != "png" && recipe.panel != "plots")
    return Error{"render: ." + recipe.output + " figures are of the plots panel (--panel plots)"};
  const int width = recipe.width * recipe.scale, height = recipe.height * recipe.scale;
  auto context = create_headless_context(width, height);
  if (!context) return context.error();
  HeadlessGui gui(static_cast<float>(recipe.scale), request.layout_file);  // the layout is written at its end
  if (Status s = widgets::init_gl_renderer(); !s) return s.error();
  gui.renderer = true;
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 60.0f;
  map_keys_like_glfw(io);

  auto model = std::make_unique<widgets::ViewerModel>();
  model->configure(request.session_method ? std::nullopt : std::optional(recipe.method), recipe.params);
  if (Status s = open_document(*model, false, recipe.database_path); !s) return s.error();
  if (check_hashes && !recipe.database_hash.empty() &&
      recipe.database_hash != model->database()->info.content_hash)
    return Error{recipe.database_path + ": the database changed since the figure was made (content hash " +
                 model->database()->info.content_hash + ", recipe has " + recipe.database_hash + ")"};
  if (Status s = open_document(*model, true, recipe.session_path); !s) return s.error();
  const std::string session_hash = widgets::session_content_hash(*model->session());
  if (check_hashes && !recipe.session_hash.empty() && recipe.session_hash != session_hash)
    return Error{recipe.session_path + ": the session's measurements changed since the figure was made"};
  if (recipe.step >= model->steps())
    return Error{"render: --step " + std::to_string(recipe.step) + " is past the session's last step " +
                 std::to_string(model->steps() - 1)};
  recipe.method = model->method();
  model->wait_for_run();
  if (model->run_summary().state == engine::RunState::failed)
    return Error{"render: recognition failed: " + model->run_summary().error};
  if (!model->snapshot(recipe.step)) {
    const auto* error = model->log().last_error();
    return Error{"render: no results for step " + std::to_string(recipe.step) +
                 (error ? " (" + error->text + ")" : std::string())};
  }
  model->set_step(recipe.step);
  model->select_hypothesis(recipe.selected_id);

  RenderOutcome outcome;
  outcome.from_cache = model->run_summary().from_cache;
  auto ui = std::make_unique<widgets::ViewerUi>();
  ui->scale = static_cast<float>(recipe.scale);
  ui->headless = true;
  ui->persisted_layout = !request.layout_file.empty();
  if (recipe.panel != "window") ui->only_panel = recipe.panel;
  // File > Export figure in a script: the recipe the GUI would render, written to <out folder>/exports/.
  ui->export_figure = [&](const widgets::ExportChoice& choice) {
    auto r = widgets::export_recipe(*model, *ui, choice, recipe.width, recipe.height);
    auto saved = r ? widgets::save_export_recipe(
                         *r, (std::filesystem::path(png_path).parent_path() / "exports").string(),
                         std::to_string(outcome.export_recipes.size()))
                   : Result<std::string>(r.error());
    if (saved)
      outcome.export_recipes.push_back(*saved);
    else
      model->log().error(saved.error().message);
  };
  widgets::PanelContext ctx{*model, *ui};
  widgets::load_view_settings(ctx, recipe.panel_settings);

  if (!request.input_script.empty()) {  // scripted input (tests of interactive panels), then kFrames
    auto actions = widgets::load_input_script(request.input_script);
    if (!actions) return actions.error();
    widgets::InputPlayer player(std::move(*actions));
    for (int frame = 0; frame < kFrames || !player.done(); ++frame) {
      if (Status s = player.before_frame(io); !s) return s.error();
      widgets::begin_imgui_frame();
      (void)widgets::draw_viewer_frame(*model, *ui);
      widgets::end_imgui_frame(width, height);
      model->wait_for_run();  // an engine restarted by the script finishes before the next frame
    }
  }
  for (int frame = 0; frame < kFrames; ++frame) {
    widgets::begin_imgui_frame();
    // No window focused (a focused window's title bar is lit): a window figure does not depend on
    // which panel the viewer's user clicked last.
    if (recipe.panel == "window") ImGui::SetWindowFocus(nullptr);
    (void)widgets::draw_viewer_frame(*model, *ui);
    widgets::end_imgui_frame(width, height);
  }
  if (recipe.output == "png") {
    const auto pixels = widgets::read_framebuffer_rgba(width, height);
    if (Status s = widgets::write_png(png_path, width, height, pixels); !s) return s.error();
  } else {  // pdf / eps (+ csv beside) or csv: the plots' data at the step the frames show
    auto plots = write_plots_figure(recipe, *model, png_path, width, height);
    if (!plots) return plots.error();
    outcome.csv_path = plots->csv_path;
  }
  outcome.width = width;
  outcome.height = height;
  outcome.png_path = png_path;

  if (request.write_recipe) {
    // What the image shows: scripted input may have changed the step, selection or parameters.
    recipe.session_path = model->session_path();  // File > Open in a script may have changed them
    recipe.database_path = model->database_path();
    recipe.step = model->step();
    recipe.selected_id = model->selected_id();
    recipe.method = model->method();
    recipe.params = model->params();
    recipe.session_hash = widgets::session_content_hash(*model->session());
    recipe.database_hash = model->database()->info.content_hash;
    recipe.panel_settings = widgets::save_view_settings(ctx, recipe.panel);
    outcome.recipe_path = widgets::recipe_path_for(png_path);
    if (Status s = widgets::save_recipe(recipe, outcome.recipe_path); !s) return s.error();
  }
  ui.reset();  // GL resources go while the context is current
  model.reset();
  return outcome;
}

}  // namespace haptoscope::app
