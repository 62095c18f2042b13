// Lineage panel: the hypotheses' rank river over all steps at full size (lineage_view.hpp), for
// figures of the thesis's Fig. 10.6 kind (`haptoscope render ... --panel lineage`). The Hypotheses
// panel shows the same river under its table.

#include <imgui.h>

#include <algorithm>

#include "widgets/lineage_view.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {
struct LineagePanelState {
  int k = 10;
  LineageViewState view;
};
}  // namespace

void draw_lineage_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<LineagePanelState>("lineage");
  if (!ctx.model.current()) {
    ImGui::TextDisabled(ctx.model.database() ? "step not computed yet" : "no results: open a database");
    return;
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  ImGui::SliderInt("top k", &s.k, 1, 50);
  ImGui::SameLine();
  ImGui::TextDisabled(
      "rank of each hypothesis over the steps (colour: object); hover names it, click goes there");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  draw_lineage(ctx, s.view, s.k, avail.x, avail.y);
}

nlohmann::json save_lineage_settings(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<LineagePanelState>("lineage");
  const auto& r = s.view.plot_rect;
  return {{"k", s.k},
          {"plot_rect", {r[0], r[1], r[2], r[3]}},
          {"steps", s.view.lineage.steps},
          {"bands", s.view.lineage.bands.size()}};
}

void load_lineage_settings(PanelContext& ctx, const nlohmann::json& j) {
  auto& s = ctx.ui.panel_state<LineagePanelState>("lineage");
  if (j.contains("k") && j["k"].is_number_integer()) s.k = std::clamp(j["k"].get<int>(), 1, 50);
}

}  // namespace haptoscope::widgets
