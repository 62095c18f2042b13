#include <array>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {
bool movable_run(const ViewerModel& model) { return model.method() == recognition::Method::bricpsf_movable; }

// Default layout for a 16:10 window: Timeline across the top, views in the middle row, tables below;
// panels in the same slot are tabs of one window.
const std::array kPanels = {
    PanelInfo{"timeline", "Timeline", slot::top, draw_timeline_panel},
    PanelInfo{"scene", "3-D Scene", slot::left, draw_scene_panel, save_scene_settings, load_scene_settings},
    PanelInfo{"tactile", "Tactile Images", slot::center, draw_tactile_panel, save_tactile_settings,
              load_tactile_settings},
    PanelInfo{"plots", "Plots", slot::right, draw_plots_panel},
    PanelInfo{"hypotheses", "Hypotheses", slot::bottom_left, draw_hypotheses_panel, save_hypotheses_settings,
              load_hypotheses_settings},
    PanelInfo{"parameters", "Parameters", slot::bottom_center, draw_parameters_panel,
              save_parameters_settings},
    PanelInfo{"session", "Session info", slot::bottom_right, draw_session_panel},
    PanelInfo{"log", "Log", slot::bottom_right, draw_log_panel},
    PanelInfo{"annotations", "Annotations", slot::right, draw_annotation_panel},
    PanelInfo{"ab_compare", "A/B comparison", slot::bottom_left, draw_ab_compare_panel,
              save_ab_compare_settings, load_ab_compare_settings},
    PanelInfo{"hypothesis_map", "Hypothesis Map", slot::center, draw_hypothesis_map_panel,
              save_hypothesis_map_settings, load_hypothesis_map_settings, movable_run},
    PanelInfo{"lineage", "Lineage", slot::bottom_left, draw_lineage_panel, save_lineage_settings,
              load_lineage_settings},
    PanelInfo{"parts", "Parts", slot::center, draw_parts_panel, save_parts_settings, load_parts_settings},
};
}  // namespace

std::span<const PanelInfo> panels() { return kPanels; }

const PanelInfo* find_panel(const std::string& name) {
  for (const PanelInfo& p : kPanels)
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace haptoscope::widgets
