#pragma once
// One viewer frame, the same in every context provider: polls the engine, applies the keyboard
// shortcuts and playback, draws the menu bar and the open panels (or only ui.only_panel, filling the
// display). Call between begin_imgui_frame() and end_imgui_frame().

#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::widgets {

struct FrameResult {
  bool quit = false;  // File > Quit
};

FrameResult draw_viewer_frame(ViewerModel& model, ViewerUi& ui);

}  // namespace haptoscope::widgets
