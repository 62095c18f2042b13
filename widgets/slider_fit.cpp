#include "widgets/slider_fit.hpp"

#include <cstdio>

namespace haptoscope::widgets {

SliderFit fit_slider(std::span<const char* const> formats, float widest, float available, float frame_padding,
                     const TextWidth& text_width) {
  SliderFit fit;
  for (const char* format : formats) {
    char text[64];
    std::snprintf(text, sizeof(text), format, static_cast<double>(widest));
    fit.format = format;
    fit.text_width = text_width(text);
    fit.width = fit.text_width + 2.0f * frame_padding;
    if (fit.width <= available) return fit;
  }
  if (available < fit.width) fit.width = available > 1.0f ? available : 1.0f;
  return fit;
}

}  // namespace haptoscope::widgets
