#pragma once
// Renders a figure recipe headlessly (OSMesa): opens the session and database, runs (or loads from
// the results cache) the recognition, draws the viewer frame with the recipe's panel, step, camera
// and layers at width*scale x height*scale pixels by re-rendering (not scaling an image), and writes
// the PNG plus its recipe (with the panels' settings as rendered) beside it.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "widgets/figure_recipe.hpp"

namespace haptoscope::app {

struct RenderOutcome {
  int width = 0, height = 0;                // pixels written
  std::string png_path, recipe_path;        // png_path: the figure written (.png, .pdf, .eps or .csv)
  std::string csv_path;                     // plots: the CSV of the data (beside a .pdf/.eps, or the figure)
  std::vector<std::string> export_recipes;  // File > Export figure in the input script: recipes written
  bool from_cache = false;                  // the recognition results came from the session's results table
};

struct RenderRequest {
  widgets::FigureRecipe recipe;
  std::string png_path;
  bool session_method = false;    // ignore recipe.method: the session's default (render without --method)
  bool check_hashes = false;      // the session and database must match the recipe's hashes (figure)
  bool write_recipe = true;       // the recipe beside the PNG
  std::string input_script = {};  // non-empty: JSON input actions played first (widgets/input_script.hpp)
  // Non-empty: the window layout file (imgui.ini format), read at the start and written at the end, the
  // windows placed by it as in the GUI (ViewerUi::persisted_layout) instead of the fixed default layout.
  std::string layout_file = {};
};

[[nodiscard]] Result<RenderOutcome> render_recipe(RenderRequest request);

}  // namespace haptoscope::app
