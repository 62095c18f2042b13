#pragma once
// The tick labels under the Tactile Images colour bar (0 .. foam thickness in mm): the finest step of
// 0.5, 1, 2, 5, 10, ... mm whose labels all fit the bar's width without overlapping (a gap of `gap`
// pixels between neighbours), the last one carrying the unit ("4 mm"). In a bar too narrow for any
// step only the two ends are labelled, and in one too narrow for those only "0". No ImGui here: the
// caller passes the text width (ImGui::CalcTextSize in the panel, a fixed width per character in tests).

#include <functional>
#include <string>
#include <vector>

namespace haptoscope::widgets {

struct BarLabel {
  std::string text;
  double value_mm = 0.0;  // the tick's value
  float x0 = 0, x1 = 0;   // the label's extent, pixels from the bar's left edge (0 <= x0 < x1 <= width)
};

using TextWidth = std::function<float(const std::string&)>;

[[nodiscard]] std::vector<BarLabel> colour_bar_labels(double foam_mm, float width, float gap,
                                                      const TextWidth& text_width);

}  // namespace haptoscope::widgets
