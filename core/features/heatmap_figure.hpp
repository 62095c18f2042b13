#pragma once
// Square heat-map figures of distance matrices (the feature study's Figures 4.1-4.4) as PNG: labelled
// rows and columns, a title and a colour bar. OpenCV stays inside heatmap_figure.cpp.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::features {

struct HeatmapFigure {
  std::vector<std::string> title;   // one line each, the first one larger
  std::string colorbar_label;       // written along the colour bar, e.g. "distance / max"
  std::vector<std::string> labels;  // row i and column i
  std::vector<int> groups;          // optional, one per label: a darker line where the group changes
  Eigen::MatrixXd values;           // labels.size() squared, >= 0; drawn as values / values.maxCoeff()
};

// Where things are, in pixels: the grid of cells starts at (grid_x, grid_y), cell (i, j) (row i,
// column j) covers [grid_x + j * cell, grid_x + (j + 1) * cell) x [grid_y + i * cell, ...).
struct HeatmapLayout {
  int width = 0;
  int height = 0;
  int grid_x = 0;
  int grid_y = 0;
  int cell = 0;
};

[[nodiscard]] HeatmapLayout heatmap_layout(const HeatmapFigure& figure);

// The colour of a normalised value t in [0, 1] (clamped), as R, G, B: the thesis's scale from bright
// yellow (0: alike) through orange to dull red (1: most distinct).
[[nodiscard]] std::array<std::uint8_t, 3> heatmap_rgb(double t);

// Draws and writes the figure. Errors: values not square or not matching the labels, negative or
// non-finite values, unwritable path.
[[nodiscard]] Status write_heatmap_png(const HeatmapFigure& figure, const std::string& path);

}  // namespace haptoscope::features
