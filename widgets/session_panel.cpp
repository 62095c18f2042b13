// Session info panel: the session's metadata, sensors, ground truth and the database and run.

#include <imgui.h>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

void draw_session_panel(PanelContext& ctx) {
  const session::Session* s = ctx.model.session();
  if (!s) {
    ImGui::TextDisabled("no session open (File > Open session, Ctrl+O)");
  } else {
    const auto& m = s->metadata;
    ImGui::TextWrapped("%s", ctx.model.session_path().c_str());
    ImGui::TextWrapped("%zu steps, preset %s, strategy %s, seed %llu", s->steps.size(), m.preset.c_str(),
                       m.strategy.c_str(), static_cast<unsigned long long>(m.seed));
    ImGui::TextWrapped("recorded %s by Haptoscope %s", m.created_utc.c_str(), m.tool_version.c_str());
    ImGui::Text("%zu %s pads%s", s->sensors.size(), m.sensor_kind.c_str(),
                m.movable ? ", movable object" : "");
    if (s->has_ground_truth)
      ImGui::Text("ground truth: %s", s->ground_truth.object.c_str());
    else
      ImGui::TextDisabled("no ground truth");
  }
  ImGui::Separator();
  if (const database::Database* db = ctx.model.database()) {
    ImGui::TextWrapped("database %s", ctx.model.database_path().c_str());
    ImGui::TextWrapped("%zu objects, content %.12s", db->objects.size(), db->info.content_hash.c_str());
  } else {
    ImGui::TextDisabled("no database open (File > Open database)");
  }
  const auto& r = ctx.model.run_summary();
  ImGui::TextWrapped("run %s: %s, params %s, seed %llu", engine::to_string(r.state), r.method.c_str(),
                     r.params_hash.c_str(), static_cast<unsigned long long>(r.seed));
  if (const auto& snap = ctx.model.current())
    ImGui::TextWrapped("step %d: %zu contact points, %zu free-space points, %.0f ms", snap->step,
                       snap->cumulative_cloud.size(), snap->free_space_cloud.size(), snap->times.total_ms);
}

}  // namespace haptoscope::widgets
