#pragma once
// The Plots panel's data: per published step, the rank of the true object (1-based; NaN when it is
// not among the hypotheses), the top-1 weight and the top-1 pose error (mm, METHOD.md §11, bounded
// at 40 mm). Also written as CSV next to exported plots.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {

struct PlotSeries {
  std::vector<double> step, true_rank, top1_weight, pose_error_mm;
};

[[nodiscard]] PlotSeries plot_series(const ViewerModel& model);
[[nodiscard]] std::string plot_series_csv(const PlotSeries& series);  // header + one line per step
[[nodiscard]] Status write_plot_series_csv(const PlotSeries& series, const std::string& path);

}  // namespace haptoscope::widgets
