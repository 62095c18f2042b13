#pragma once
// The plots panel's non-image figures (issue 5 §3), written by the headless renderer after the frames:
// "pdf" / "eps" vector charts (widgets/plots_vector_export.hpp) with the CSV of their data beside
// (FILE.csv), or "csv" alone. Needs the renderer's current GL context for the vector charts.

#include <string>

#include "core/common/result.hpp"
#include "widgets/figure_recipe.hpp"
#include "widgets/viewer_model.hpp"

namespace haptoscope::app {

// The output a figure path asks for from its extension: "png", "pdf", "eps" or "csv"; an error naming
// the path otherwise. Not png: only the plots panel has them.
[[nodiscard]] Result<std::string> figure_output_of(const std::string& path, const std::string& panel);

struct PlotsOutcome {
  std::string csv_path;  // the CSV written (beside a PDF/EPS, or the figure itself)
};

// Writes `path` as recipe.output says (not "png"). width x height: the page in points.
[[nodiscard]] Result<PlotsOutcome> write_plots_figure(const widgets::FigureRecipe& recipe,
                                                      const widgets::ViewerModel& model,
                                                      const std::string& path, int width, int height);

}  // namespace haptoscope::app
