#pragma once
// A slider that shows its value as text ("opacity 0.35") sized so that the text is never clipped: the
// first of `formats` (longest first) whose text at its widest fits the width the toolbar row can give
// (`available`), the frame then as wide as that text plus the frame padding on both sides. When not even
// the last format fits, the last one at the available width (a panel a few pixels wide). No ImGui here:
// the caller passes the text width (ImGui::CalcTextSize; a fixed width per character in tests).

#include <span>
#include <string>

#include "widgets/colour_bar_labels.hpp"

namespace haptoscope::widgets {

struct SliderFit {
  const char* format = "";
  float width = 0.0f;       // the slider's frame width
  float text_width = 0.0f;  // the widest text of the format (at `widest`)
};

[[nodiscard]] SliderFit fit_slider(std::span<const char* const> formats, float widest, float available,
                                   float frame_padding, const TextWidth& text_width);

}  // namespace haptoscope::widgets
