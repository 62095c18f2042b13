#include "app/render/figure_output.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "widgets/plot_series.hpp"
#include "widgets/plots_vector_export.hpp"

namespace haptoscope::app {

Result<std::string> figure_output_of(const std::string& path, const std::string& panel) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (!widgets::is_figure_output(ext))
    return Error{"--out " + path + ": expected a .png, .pdf, .eps or .csv file (got \"" + ext + "\")"};
  if (ext != "png" && panel != "plots")
    return Error{"--out " + path + ": ." + ext + " figures are of the plots panel (--panel plots); panel " +
                 panel + " gives .png"};
  return ext;
}

Result<PlotsOutcome> write_plots_figure(const widgets::FigureRecipe& recipe,
                                        const widgets::ViewerModel& model, const std::string& path, int width,
                                        int height) {
  namespace fs = std::filesystem;
  const widgets::PlotSeries series = widgets::plot_series(model);
  PlotsOutcome outcome;
  outcome.csv_path = recipe.output == "csv" ? path : fs::path(path).replace_extension(".csv").string();
  if (recipe.output != "csv") {
    widgets::VectorFormat format{};
    if (!widgets::parse_vector_format(recipe.output, format))
      return Error{path + ": not a vector figure output \"" + recipe.output + "\""};
    widgets::VectorPlotsRequest request;
    request.series = series;
    request.total_steps = model.steps();
    request.current_step = model.step();
    request.has_ground_truth = model.ground_truth() != nullptr;  // annotated or recorded
    request.width = width;
    request.height = height;
    request.title = "Haptoscope plots: " + fs::path(recipe.session_path).filename().string() + ", " +
                    recognition::to_string(recipe.method) + ", step " + std::to_string(model.step());
    if (Status s = widgets::write_vector_plots(request, format, path); !s) return s.error();
  }
  if (Status s = widgets::write_plot_series_csv(series, outcome.csv_path); !s) return s.error();
  return outcome;
}

}  // namespace haptoscope::app
