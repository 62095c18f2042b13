#pragma once
// The figure recipe of an export chosen in the viewer (File > Export figure, Ctrl+E): the open session
// and database (absolute paths, content hashes), method, parameters, step, selection, every panel's
// view settings, and the choice (panel, output type, scale). Both providers use it: the GLFW window
// renders the recipe in a child haptoscope-render; the headless renderer writes it (tests).

#include <string>

#include "core/common/result.hpp"
#include "widgets/figure_recipe.hpp"
#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::widgets {

// window_width x window_height: the whole window's size (points) when the choice is "window"; one panel
// gets the content area it has on screen (the image: that area with a title bar and padding, times the
// scale; 900x700 when the panel is not shown). An error when no session or database is open.
[[nodiscard]] Result<FigureRecipe> export_recipe(ViewerModel& model, ViewerUi& ui, const ExportChoice& choice,
                                                 int window_width, int window_height);

// Writes the recipe as folder/figure-<panel>-step<K>-<stamp>.json (folder created) and returns its path.
[[nodiscard]] Result<std::string> save_export_recipe(const FigureRecipe& recipe, const std::string& folder,
                                                     const std::string& stamp);

}  // namespace haptoscope::widgets
