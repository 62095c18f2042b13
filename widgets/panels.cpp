#include <array>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {
// Default layout for a 16:10 window: Timeline across the top, views in the middle row, tables below.
const std::array kPanels = {
    PanelInfo{"scene",
              "3-D Scene",
              {0.0f, 0.0f, 0.5f, 0.62f},
              draw_scene_panel,
              save_scene_settings,
              load_scene_settings},
    PanelInfo{"annotations", "Annotations", {0.72f, 0.0f, 0.28f, 1.0f}, draw_annotation_panel},
    PanelInfo{"ab_compare", "A/B comparison", {0.0f, 0.5f, 0.72f, 0.5f}, draw_ab_compare_panel,
              save_ab_compare_settings, load_ab_compare_settings},
};
}  // namespace

std::span<const PanelInfo> panels() { return kPanels; }

const PanelInfo* find_panel(const std::string& name) {
  for (const PanelInfo& p : kPanels)
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace haptoscope::widgets
