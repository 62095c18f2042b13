#include "widgets/export_recipe.hpp"

#include <algorithm>
#include <filesystem>

#include "widgets/panel.hpp"
#include "widgets/view_settings.hpp"

namespace haptoscope::widgets {

Result<FigureRecipe> export_recipe(ViewerModel& model, ViewerUi& ui, const ExportChoice& choice,
                                   int window_width, int window_height) {
  if (!model.session() || !model.database()) return Error{"export: open a session and a database first"};
  if (choice.panel != "window" && !find_panel(choice.panel))
    return Error{"export: unknown panel \"" + choice.panel + "\""};
  if (choice.output != "png" && choice.panel != "plots")
    return Error{"export: " + choice.output + " is for the Plots panel; " + choice.panel + " exports as png"};
  FigureRecipe r;
  r.session_path = std::filesystem::absolute(model.session_path()).string();
  r.session_hash = session_content_hash(*model.session());
  r.database_path = std::filesystem::absolute(model.database_path()).string();
  r.database_hash = model.database()->info.content_hash;
  r.method = model.method();
  r.params = model.params();
  r.step = model.step();
  r.panel = choice.panel;
  r.output = is_figure_output(choice.output) ? choice.output : "png";
  r.scale = choice.output == "png" ? std::clamp(choice.scale, 1, 4) : 1;
  if (choice.panel == "window") {
    r.width = std::clamp(window_width, 16, 8192);
    r.height = std::clamp(window_height, 16, 8192);
  } else if (const auto size = panel_figure_size(ui, choice.panel)) {  // the panel as on screen
    r.width = std::clamp(size->width, 16, 8192);
    r.height = std::clamp(size->height, 16, 8192);
  } else {  // not drawn (closed, or a hidden tab): the headless default size
    r.width = 900;
    r.height = 700;
  }
  r.selected_id = model.selected_id();
  PanelContext ctx{model, ui};
  r.panel_settings = save_view_settings(ctx);
  return r;
}

Result<std::string> save_export_recipe(const FigureRecipe& recipe, const std::string& folder,
                                       const std::string& stamp) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return make_error(folder, "", "cannot create the figures folder: " + ec.message());
  const std::string name =
      "figure-" + recipe.panel + "-step" + std::to_string(recipe.step) + "-" + stamp + ".json";
  const std::string path = (fs::absolute(folder) / name).string();
  if (Status s = save_recipe(recipe, path); !s) return s.error();
  return path;
}

}  // namespace haptoscope::widgets
