#pragma once
// Annotation actions that work in the whole viewer, whichever panels are open (issue 7): Ctrl+Z /
// Ctrl+Shift+Z (Ctrl+Y) outside text fields, the Edit menu (Undo/Redo named after the edit), and the
// "results stale" indicator in the menu bar with Re-run. viewer_frame.cpp calls them every frame.

#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {

// Undo / redo of the session's annotations when the keys are pressed (text fields keep their own).
void apply_annotation_shortcuts(ViewerModel& model);
// The Edit menu; call between BeginMainMenuBar and EndMainMenuBar. Items "menu.edit",
// "menu.edit.undo", "menu.edit.redo" for input scripts.
void draw_annotation_edit_menu(ViewerModel& model);
// In the menu bar: "Results stale: step validity (step 2), ..." with a Re-run button
// ("menu.rerun") while the shown results do not match the annotations.
void draw_stale_results_indicator(ViewerModel& model);

}  // namespace haptoscope::widgets
