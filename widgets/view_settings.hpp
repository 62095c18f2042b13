#pragma once
// Every display option of a figure (issue 5 §3), for its recipe: each panel's settings (camera, layers,
// toggles, opacity, colour mode, k; PanelInfo::save_settings) and, under "window", which panels are
// open, where each window is and which tab it shows, and each panel's content size (pixels at scale
// 1). load_view_settings() restores them before a headless render, so that `haptoscope figure` draws
// what the GUI showed when it exported.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

// only_panel empty or "window": every panel's settings and the window's; else that panel's alone.
[[nodiscard]] nlohmann::json save_view_settings(PanelContext& ctx, const std::string& only_panel = "");
// Ignores what it does not know (recipes of older versions restore what they have).
void load_view_settings(PanelContext& ctx, const nlohmann::json& panel_settings);

// The image size (points at scale 1) of a figure of one panel that gives the panel the content area
// it had in the last frame drawn (ViewerUi::drawn_content: the panel's window minus its title bar and
// padding); nullopt when the panel was not drawn (a closed panel or a hidden tab).
struct FigureSize {
  int width = 0, height = 0;
};
[[nodiscard]] std::optional<FigureSize> panel_figure_size(const ViewerUi& ui, const std::string& panel);

}  // namespace haptoscope::widgets
