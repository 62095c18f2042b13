#pragma once
// The Plots panel's charts as a vector figure (issue 5 §3): rank of the true object, top-1 weight and
// top-1 pose error vs step (the same PlotSeries the panel draws), the current step marked, built as
// VTK charts and written by VTK's GL2PS exporter as PDF or EPS (vector paths and text, no raster).
// VTK's GL2PS SVG output drops the geometry on this platform (DESIGN.md), so SVG is not offered.
// Needs a current OpenGL context (the headless renderer's OSMesa buffer); GUI-thread only.

#include <string>

#include "core/common/result.hpp"
#include "widgets/plot_series.hpp"

namespace haptoscope::widgets {

enum class VectorFormat { pdf, eps };

struct VectorPlotsRequest {
  PlotSeries series;
  int total_steps = 0;            // steps in the session (the step axis runs 0 .. total_steps - 1)
  int current_step = 0;           // marked by a vertical orange line
  bool has_ground_truth = true;   // false: only the top-1 weight chart (rank and pose error need the truth)
  int width = 900, height = 700;  // page size in points (1 pixel of the panel = 1 pt)
  std::string title;              // document title (e.g. the session file name)
};

// Writes `path` (its extension is replaced by .pdf or .eps as `format` says). Errors name the file.
[[nodiscard]] Status write_vector_plots(const VectorPlotsRequest& request, VectorFormat format,
                                        const std::string& path);

// "pdf" / "eps" (lower case, with or without a dot) -> the format; false for anything else.
[[nodiscard]] bool parse_vector_format(const std::string& extension, VectorFormat& format);

}  // namespace haptoscope::widgets
