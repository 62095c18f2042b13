#include "widgets/colour_bar_labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace haptoscope::widgets {

namespace {

std::string tick_text(double value, bool last) {
  char buf[32];
  const bool whole = std::abs(value - std::round(value)) < 1e-9;
  std::snprintf(buf, sizeof(buf), whole ? "%.0f%s" : "%.1f%s", value, last ? " mm" : "");
  return buf;
}

// Labels at `values` (ascending), each centred under its value and kept inside the bar.
std::vector<BarLabel> place(const std::vector<double>& values, double foam_mm, float width,
                            const TextWidth& text_width) {
  std::vector<BarLabel> labels;
  for (std::size_t i = 0; i < values.size(); ++i) {
    BarLabel l;
    l.value_mm = values[i];
    l.text = tick_text(values[i], i + 1 == values.size());
    const float w = text_width(l.text);
    const float centre = static_cast<float>(width * values[i] / foam_mm);
    l.x0 = std::clamp(centre - 0.5f * w, 0.0f, std::max(0.0f, width - w));
    l.x1 = l.x0 + w;
    labels.push_back(std::move(l));
  }
  return labels;
}

bool fits(const std::vector<BarLabel>& labels, float width, float gap) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].x1 > width) return false;
    if (i > 0 && labels[i - 1].x1 + gap > labels[i].x0) return false;
  }
  return true;
}

}  // namespace

std::vector<BarLabel> colour_bar_labels(double foam_mm, float width, float gap, const TextWidth& text_width) {
  if (!(foam_mm > 0.0) || !(width > 0.0f)) return {};
  // Steps 0.5, 1, 2, 5, 10, 20, 50, ... mm up to the whole range.
  std::vector<double> steps;
  for (double decade = 0.1; decade <= foam_mm * 10.0; decade *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (decade * m >= 0.5 - 1e-12 && decade * m <= foam_mm + 1e-12) steps.push_back(decade * m);
  for (double step : steps) {
    std::vector<double> values;
    for (int k = 0; k * step <= foam_mm + 1e-9; ++k) values.push_back(k * step);
    // The end of the bar is labelled too; a tick just before it would crowd it, so it goes.
    if (foam_mm - values.back() > 1e-9) {
      if (values.size() > 1 && foam_mm - values.back() < 0.5 * step) values.pop_back();
      values.push_back(foam_mm);
    }
    if (values.size() < 3) break;  // the two ends alone: below
    auto labels = place(values, foam_mm, width, text_width);
    if (fits(labels, width, gap)) return labels;
  }
  auto ends = place({0.0, foam_mm}, foam_mm, width, text_width);
  if (fits(ends, width, gap)) return ends;
  auto zero = place({0.0}, foam_mm, width, text_width);
  zero.front().text = "0 mm";
  zero.front().x1 = zero.front().x0 + text_width(zero.front().text);
  if (fits(zero, width, gap)) return zero;
  return {};
}

}  // namespace haptoscope::widgets
