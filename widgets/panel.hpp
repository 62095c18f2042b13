#pragma once
// A viewer panel: one ImGui window drawn from the model's current snapshot (immediate mode: no cached
// copies of the data; VTK views keep only GL resources and rebuild their input when the snapshot
// changes). Panels are listed in panels.cpp; widgets/README.md says how to add one.

#include <nlohmann/json.hpp>
#include <span>

#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace haptoscope::widgets {

struct PanelContext {
  ViewerModel& model;
  ViewerUi& ui;
};

struct PanelRect {  // default placement as fractions of the work area (below the menu bar)
  float x = 0, y = 0, w = 1, h = 1;
};

// The default layout's slots (fractions of the work area). Panels given the same slot share one
// window as tabs, so that panels added in parallel do not overlap.
namespace slot {
inline constexpr PanelRect top{0.0f, 0.0f, 1.0f, 0.09f};
inline constexpr PanelRect left{0.0f, 0.09f, 0.42f, 0.56f};
inline constexpr PanelRect center{0.42f, 0.09f, 0.30f, 0.56f};
inline constexpr PanelRect right{0.72f, 0.09f, 0.28f, 0.56f};
inline constexpr PanelRect bottom_left{0.0f, 0.65f, 0.48f, 0.35f};
inline constexpr PanelRect bottom_center{0.48f, 0.65f, 0.30f, 0.35f};
inline constexpr PanelRect bottom_right{0.78f, 0.65f, 0.22f, 0.35f};
}  // namespace slot

[[nodiscard]] inline bool same_rect(const PanelRect& a, const PanelRect& b) {
  return a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h;
}

struct PanelInfo {
  const char* name;   // stable id for --panel, recipes and ui.open: "scene", "timeline", ...
  const char* title;  // window title
  PanelRect rect;
  void (*draw)(PanelContext&);  // inside ImGui::Begin/End of the panel's window
  // Optional: view settings for figure recipes (camera, layers). nullptr when the panel has none.
  nlohmann::json (*save_settings)(PanelContext&) = nullptr;
  void (*load_settings)(PanelContext&, const nlohmann::json&) = nullptr;
  // Optional: true when this tab should be the one shown in its slot (headless figures, Reset layout),
  // e.g. the Hypothesis Map for a movable run.
  bool (*preferred)(const ViewerModel&) = nullptr;
};

[[nodiscard]] std::span<const PanelInfo> panels();
[[nodiscard]] const PanelInfo* find_panel(const std::string& name);  // nullptr if unknown

// The panels (one file each: widgets/<name>_panel.cpp).
void draw_timeline_panel(PanelContext& ctx);
void draw_tactile_panel(PanelContext& ctx);
nlohmann::json save_tactile_settings(PanelContext& ctx);  // where each pad's heatmap was drawn, toggles
void load_tactile_settings(PanelContext& ctx, const nlohmann::json& settings);
void draw_hypotheses_panel(PanelContext& ctx);
nlohmann::json save_hypotheses_settings(PanelContext& ctx);  // k
void load_hypotheses_settings(PanelContext& ctx, const nlohmann::json& settings);
void draw_plots_panel(PanelContext& ctx);
void draw_parameters_panel(PanelContext& ctx);
nlohmann::json save_parameters_settings(PanelContext& ctx);  // what the table drew (value fields)
void draw_session_panel(PanelContext& ctx);
void draw_log_panel(PanelContext& ctx);
void draw_scene_panel(PanelContext& ctx);
nlohmann::json save_scene_settings(PanelContext& ctx);
void load_scene_settings(PanelContext& ctx, const nlohmann::json& settings);
void draw_annotation_panel(PanelContext& ctx);  // issue 7: annotation_panel.cpp, annotation_*.cpp
void draw_ab_compare_panel(PanelContext& ctx);  // issue 7: ab_compare_panel.cpp
nlohmann::json save_ab_compare_settings(PanelContext& ctx);
void load_ab_compare_settings(PanelContext& ctx, const nlohmann::json& settings);
void draw_lineage_panel(PanelContext& ctx);  // issue 5: lineage_panel.cpp, lineage_view.cpp
nlohmann::json save_lineage_settings(PanelContext& ctx);
void load_lineage_settings(PanelContext& ctx, const nlohmann::json& settings);
void draw_hypothesis_map_panel(PanelContext& ctx);  // issue 5: hypothesis_map_panel.cpp
nlohmann::json save_hypothesis_map_settings(PanelContext& ctx);
void load_hypothesis_map_settings(PanelContext& ctx, const nlohmann::json& settings);

void draw_parts_panel(PanelContext& ctx);  // issue 6: parts_panel.cpp (regions, part matches, Fig. 9.6)
nlohmann::json save_parts_settings(PanelContext& ctx);
void load_parts_settings(PanelContext& ctx, const nlohmann::json& settings);
}  // namespace haptoscope::widgets
