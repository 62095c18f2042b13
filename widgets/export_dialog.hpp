#pragma once
// The export dialog (File > Export figure..., Ctrl+E): what to export — the whole window or one panel —
// as PNG at 1x/2x/4x (offscreen re-render), or for the Plots panel PDF / EPS (vector, with the CSV of
// the data beside) or CSV alone. Export calls ViewerUi::export_figure with the choice; the provider
// writes a figure recipe and renders it headlessly. Items for input scripts: export.panel.<name>,
// export.format.<png|pdf|eps|csv>, export.scale.<1|2|4>, export.go, export.cancel.

#include "widgets/viewer_ui.hpp"

namespace haptoscope::widgets {

struct ExportDialog {
  ExportChoice choice;
  bool open_requested = false;
};

void draw_export_dialog(ExportDialog& dialog, ViewerUi& ui);

}  // namespace haptoscope::widgets
