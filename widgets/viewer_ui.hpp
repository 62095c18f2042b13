#pragma once
// UI-only state of the viewer (which panels are open, their view settings), owned by the GUI thread
// next to the ViewerModel. Each panel keeps its own state struct here, created on first use:
//   auto& s = ui.panel_state<ScenePanelState>("scene");

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "widgets/recent_files.hpp"

namespace haptoscope::widgets {

// What File > Export figure exports (widgets/export_dialog.hpp).
struct ExportChoice {
  std::string panel = "window";  // "window" or a panel name
  std::string output = "png";    // png, or for "plots": pdf, eps (vector + CSV beside), csv
  int scale = 1;                 // png: 1, 2 or 4
};

struct ViewerUi {
  float scale = 1.0f;     // 1, 2, 4: fonts, paddings and point sizes are multiplied by it
  bool headless = false;  // OSMesa / EGL: fixed layout every frame, no ini file (unless persisted_layout)
  // The interactive viewer: while a run streams into a 3-D Scene that follows the newest step, the older
  // contacts are drawn with a point budget (widgets/scene_detail.hpp). Off (renders, figures, exports):
  // every frame draws the full cloud.
  bool progressive_scene = false;
  // Headless with a layout file (render --layout FILE): windows placed, moved and resized as in the GUI,
  // the file read at the start and written at the end (tests of Reset layout).
  bool persisted_layout = false;
  std::string only_panel;     // non-empty: draw only this panel, filling the display (render --panel)
  bool reset_layout = false;  // place every panel at its default rect on the next frame
  bool playing = false;       // Timeline play
  bool loop = false;          // playback restarts at step 0 after the last step
  double play_steps_per_second = 2.0;
  double play_accumulator = 0.0;
  std::map<std::string, bool> open;
  // Ctrl+E / File > Export figure (a dialog, then this): set by the interactive provider (writes a
  // recipe and re-renders it offscreen with the headless renderer); empty: export is not offered.
  std::function<void(const ExportChoice&)> export_figure;
  // File > Open recent and the open dialogs' recent lists; the provider loads it from
  // user_config_file("recent.json") (headless: not persisted).
  RecentFilesStore recent;

  // What the last frame drew, for figure recipes (widgets/view_settings.hpp), in pixels at `scale`:
  // each drawn panel's content area, and each window's place (key: the first panel of its slot) with
  // the tab it showed.
  struct DrawnWindow {
    float x = 0, y = 0, w = 0, h = 0;
    std::string tab;  // the panel shown (tabs), or the window's one panel
  };
  std::map<std::string, std::array<float, 2>> drawn_content;
  std::map<std::string, DrawnWindow> drawn_windows;
  // From a figure recipe (headless): the windows placed, and tabs shown, as in the GUI that exported it
  // (pixels at scale 1), instead of the default layout.
  std::map<std::string, DrawnWindow> recorded_windows;

  template <class T>
  T& panel_state(const std::string& name) {
    auto& slot = states_[name];
    if (!slot) slot = std::make_shared<T>();
    return *std::static_pointer_cast<T>(slot);
  }

 private:
  std::map<std::string, std::shared_ptr<void>> states_;
};

}  // namespace haptoscope::widgets
