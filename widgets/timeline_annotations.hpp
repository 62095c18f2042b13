#pragma once
// The Timeline's annotation row (issue 7): a flag for every bookmark and a square for every step
// label, at the step's position on the step slider; hover names them, a click jumps to the step.

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

// The x (screen pixels) of the slider grab's centre when an integer slider over 0..steps-1 of frame
// [slider_x, slider_x + slider_w] shows `step` (the grab geometry of ImGui 1.86's SliderBehavior:
// 2 px padding, grab max(usable / steps, GrabMinSize) wide), so markers sit under the grab.
[[nodiscard]] float slider_step_x(float slider_x, float slider_w, int steps, int step);

// One row under the slider: bookmarks (magenta flags) and step labels (squares coloured by label).
// Noted for input scripts as "timeline.annotations".
void draw_timeline_annotations(PanelContext& ctx, float slider_x, float slider_w, int steps);

// Marker colours (RGB), also for tests reading the image back.
inline constexpr unsigned char kBookmarkRgb[3] = {230, 60, 200};

}  // namespace haptoscope::widgets
