#include <array>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {
// Default layout for a 16:10 window: Timeline across the top, views in the middle row, tables below.
const std::array kPanels = {
    PanelInfo{"timeline", "Timeline", {0.0f, 0.0f, 1.0f, 0.09f}, draw_timeline_panel},
    PanelInfo{"scene", "3-D Scene", {0.0f, 0.09f, 0.42f, 0.56f}, draw_scene_panel, save_scene_settings,
              load_scene_settings},
    PanelInfo{"tactile", "Tactile Images", {0.42f, 0.09f, 0.30f, 0.56f}, draw_tactile_panel},
    PanelInfo{"plots", "Plots", {0.72f, 0.09f, 0.28f, 0.56f}, draw_plots_panel},
    PanelInfo{"hypotheses", "Hypotheses", {0.0f, 0.65f, 0.52f, 0.35f}, draw_hypotheses_panel},
    PanelInfo{"parameters", "Parameters", {0.52f, 0.65f, 0.26f, 0.35f}, draw_parameters_panel},
    PanelInfo{"session", "Session info", {0.78f, 0.65f, 0.22f, 0.16f}, draw_session_panel},
    PanelInfo{"log", "Log", {0.78f, 0.81f, 0.22f, 0.19f}, draw_log_panel},
    PanelInfo{"annotations", "Annotations", {0.72f, 0.0f, 0.28f, 1.0f}, draw_annotation_panel},
};
}  // namespace

std::span<const PanelInfo> panels() { return kPanels; }

const PanelInfo* find_panel(const std::string& name) {
  for (const PanelInfo& p : kPanels)
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace haptoscope::widgets
