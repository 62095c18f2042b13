#pragma once
// Figures of Tactile Images with their edges (thesis Fig. 8.3): one panel per image, sensel j drawn as
// a cell of `cell` pixels at (row, col) — rows downwards, columns to the right — gray by compression
// (black: no contact, white: fully compressed), edge sensels red, end points green with their
// propagation direction as a yellow line. OpenCV stays inside tactile_edge_figure.cpp.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::features {

struct TactileEdgePanel {
  std::string title;                         // drawn above the panel (short: ~12 characters per line)
  sensor::SensorLayout layout;               // rows, cols, pitches
  std::vector<double> compression;           // rows * cols, sensor::compression_image
  std::vector<sensor::TactileEdge2d> edges;  // sensor::detect_edges of that image
};

// Writes the panels side by side as one PNG. Errors: no panel, a compression image that does not
// match its layout, an unwritable path (the message names the path).
[[nodiscard]] Status write_tactile_edge_figure(const std::string& path,
                                               const std::vector<TactileEdgePanel>& panels, int cell = 14);

}  // namespace haptoscope::features
