// Parts panel (issue 6, thesis §9.3, Fig. 9.6): for a parts run, the regions of the current step (colour
// as in the 3-D Scene, status, points, the exit strategy's overlap and quality, recognised) with each
// region's top part matches, and a 3-D view of the selected match as in the thesis's Fig. 9.6: the
// region's input points red, the matched part's dense cloud blue at its pose T_world_part, the part's
// object white at the pose the match implies (T_world_part T_object_part^-1). Below, the part-fitting
// object hypotheses with the region / part matches that produced them. Clicking a region or a match
// selects it; without a selection the largest region with matches and its top match are shown.

#include <imgui.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"
#include "widgets/parts_colours.hpp"
#include "widgets/parts_run.hpp"
#include "widgets/point_layer.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {

namespace {

struct PartsPanelState {
  std::unique_ptr<VtkView> view;
  std::unique_ptr<PointLayer> object, part, input;
  int region = -1;  // selected region id (-1: automatic)
  int match = 0;    // selected match index within the region
  std::shared_ptr<const PartsStepView> built_for;
  int built_region = -2, built_match = -1;
  bool camera_set = false;
  std::optional<CameraSettings> pending_camera;
  float point_size = 5.0f;
};

// The region shown: the selection when it is alive with matches, else the largest region with matches.
const parts::RegionReport* shown_region(const PartsStepView& v, int selected) {
  if (const auto* r = v.report(selected); r != nullptr && !r->matches.empty()) return r;
  const parts::RegionReport* best = nullptr;
  for (const auto& r : v.out.regions)
    if (r.status != parts::RegionStatus::deleted && !r.matches.empty() && (!best || r.points > best->points))
      best = &r;
  return best;
}

void rebuild_view(PartsPanelState& s, const ViewerModel& model, const PartsStepView* v) {
  const geometry::Cloud none;
  s.object->set_points(none, {}, {});
  s.part->set_points(none, {}, {});
  s.input->set_points(none, {}, {});
  const auto parts_db = model.parts_run().part_database();
  const database::Database* db = model.database();
  const parts::RegionReport* r = v ? shown_region(*v, s.region) : nullptr;
  if (!r || !parts_db || !db) return;
  const std::size_t k =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(s.match, 0)), r->matches.size() - 1);
  const parts::PartMatch& m = r->matches[k];
  if (m.part < 0 || static_cast<std::size_t>(m.part) >= parts_db->size()) return;
  const parts::PartInfo& info = parts_db->info[static_cast<std::size_t>(m.part)];
  if (const PartsRegionView* rv = v->region(r->id)) s.input->set_points(rv->points, {}, kMatchInputColour);
  s.part->set_points(parts_db->parts.objects[static_cast<std::size_t>(m.part)].model.fine_points, {},
                     kMatchPartColour, m.T_world_part);
  if (info.object >= 0 && static_cast<std::size_t>(info.object) < db->objects.size())
    s.object->set_points(db->objects[static_cast<std::size_t>(info.object)].model.fine_points, {},
                         kMatchObjectColour, m.T_world_part * info.T_object_part.inverse());
}

void draw_regions_table(PartsPanelState& s, const ViewerModel& model, const PartsStepView& v,
                        const parts::RegionReport* shown) {
  const auto parts_db = model.parts_run().part_database();
  const auto part_name = [&](int p) -> std::string {
    return parts_db && p >= 0 && static_cast<std::size_t>(p) < parts_db->size()
               ? parts_db->info[static_cast<std::size_t>(p)].name
               : "?";
  };
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders |
                                ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY;
  if (!ImGui::BeginTable("##regions", 7, flags, ImVec2(0, ImGui::GetContentRegionAvail().y * 0.6f))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* h : {"region", "status", "points", "overlap", "quality", "recog.", "part matches (top 5)"})
    ImGui::TableSetupColumn(h, std::string(h).rfind("part", 0) == 0 ? ImGuiTableColumnFlags_WidthStretch : 0);
  ImGui::TableHeadersRow();
  for (const parts::RegionReport& r : v.out.regions) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    const Rgb c = region_colour(r.id);
    ImGui::ColorButton("##c", ImVec4(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f),
                       ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoBorder,
                       ImVec2(ImGui::GetFontSize(), ImGui::GetFontSize()));
    ImGui::SameLine();
    char label[32];
    std::snprintf(label, sizeof label, "%d##r%d", r.id, r.id);
    const bool deleted = r.status == parts::RegionStatus::deleted;
    if (ImGui::Selectable(label, shown == &r, deleted ? ImGuiSelectableFlags_Disabled : 0)) {
      s.region = r.id;
      s.match = 0;
    }
    note_item("parts.region." + std::to_string(r.id));
    ImGui::TableNextColumn();
    if (deleted && r.merged_into >= 0)
      ImGui::TextDisabled("deleted > %d", r.merged_into);
    else
      ImGui::TextUnformatted(parts::to_string(r.status));
    ImGui::TableNextColumn();
    ImGui::Text("%d", r.points);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", r.exit.overlap);
    ImGui::TableNextColumn();
    ImGui::Text("%.3g", r.exit.quality);
    ImGui::TableNextColumn();
    if (r.exit.recognised)
      ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.45f, 1.0f), "yes");
    else
      ImGui::TextDisabled("no");
    ImGui::TableNextColumn();
    for (std::size_t i = 0; i < r.matches.size() && i < 5; ++i) {
      if (i > 0) ImGui::SameLine();
      char m[96];
      std::snprintf(m, sizeof m, "%s##m%d_%zu", part_name(r.matches[i].part).c_str(), r.id, i);
      const bool on = shown == &r && static_cast<std::size_t>(std::max(s.match, 0)) == i;
      if (ImGui::Selectable(m, on, 0, ImVec2(ImGui::CalcTextSize(m, nullptr, true).x, 0))) {
        s.region = r.id;
        s.match = static_cast<int>(i);
      }
      note_item("parts.match." + std::to_string(r.id) + "." + std::to_string(i));
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("match %zu of region %d: %s\nweight (Eq 5.1) %.4g, ln %.4g", i + 1, r.id,
                          part_name(r.matches[i].part).c_str(), r.matches[i].weight, r.matches[i].log_weight);
    }
  }
  ImGui::EndTable();
}

void draw_object_hypotheses(const ViewerModel& model, const PartsStepView& v) {
  const auto parts_db = model.parts_run().part_database();
  const database::Database* db = model.database();
  if (!parts_db || !db) return;
  ImGui::TextDisabled("part-fitting object hypotheses (Algorithms 2, 3; weight Eq 9.2): %zu",
                      v.out.objects.size());
  for (std::size_t i = 0; i < v.out.objects.size() && i < 5; ++i) {
    const parts::ObjectHypothesis& h = v.out.objects[i];
    std::string line = std::to_string(i + 1) + ". " +
                       (h.object >= 0 && static_cast<std::size_t>(h.object) < db->objects.size()
                            ? db->objects[static_cast<std::size_t>(h.object)].info.name
                            : std::string("?"));
    char w[48];
    std::snprintf(w, sizeof w, "  weight %.3g  from", h.weight);
    line += w;
    for (const parts::FittedPart& p : h.parts) {
      if (p.region < 0 || static_cast<std::size_t>(p.region) >= v.out.fitting_input.size()) continue;
      const parts::RegionMatches& rm = v.out.fitting_input[static_cast<std::size_t>(p.region)];
      if (p.match < 0 || static_cast<std::size_t>(p.match) >= rm.matches.size()) continue;
      const int part = rm.matches[static_cast<std::size_t>(p.match)].part;
      char f[128];
      std::snprintf(f, sizeof f, "  region %d: %s (Eq 9.3 %.2f)", rm.region,
                    part >= 0 && static_cast<std::size_t>(part) < parts_db->size()
                        ? parts_db->info[static_cast<std::size_t>(part)].name.c_str()
                        : "?",
                    p.errors);
      line += f;
    }
    ImGui::TextUnformatted(line.c_str());
  }
}

}  // namespace

void draw_parts_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<PartsPanelState>("parts");
  const ViewerModel& model = ctx.model;
  if (model.method() != recognition::Method::parts) {
    ImGui::TextDisabled(
        "recognition by parts: choose the method \"parts\" (Parameters panel, --method parts)");
    return;
  }
  if (!s.view) {
    s.view = std::make_unique<VtkView>();
    vtkRenderer* r = s.view->renderer();
    s.object = std::make_unique<PointLayer>(r);
    s.part = std::make_unique<PointLayer>(r);
    s.input = std::make_unique<PointLayer>(r);
  }
  const std::shared_ptr<const PartsStepView> v = model.parts_run().at(model.step());
  if (!v) {
    const std::string error = model.parts_run().error();
    ImGui::TextDisabled("%s", !error.empty()      ? error.c_str()
                              : !model.database() ? "no database open: no results"
                                                  : "step not computed yet");
    return;
  }
  const parts::RegionReport* shown = shown_region(*v, s.region);
  const int shown_id = shown ? shown->id : -1;
  const int shown_match =
      shown ? std::min(std::max(s.match, 0), static_cast<int>(shown->matches.size()) - 1) : -1;
  if (v != s.built_for || shown_id != s.built_region || shown_match != s.built_match) {
    rebuild_view(s, model, v.get());
    s.built_for = v;
    s.built_region = shown_id;
    s.built_match = shown_match;
    if (!s.pending_camera) s.camera_set = false;  // frame the new match
  }
  const float size = s.point_size * ctx.ui.scale;
  s.object->set_style(std::max(1.0f, size * 0.5f), 1.0f, false);
  s.part->set_style(size * 0.8f, 1.0f, true);
  s.input->set_style(size * 1.2f, 1.0f, true);

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float table_w = std::floor(avail.x * 0.48f);
  ImGui::BeginChild("##parts_tables", ImVec2(std::max(1.0f, table_w), std::max(1.0f, avail.y)));
  ImGui::Text("step %d: %zu regions", v->step, v->regions.size());
  if (v->out.request) {
    ImGui::SameLine();
    const auto& q = *v->out.request;
    if (q.kind == exploration::ExplorationRequest::Kind::explore_region)
      ImGui::TextDisabled("  asks: explore region %d further", q.region);
    else
      ImGui::TextDisabled("  asks: go to point (%.3f, %.3f, %.3f) m", q.point.x(), q.point.y(), q.point.z());
  }
  draw_regions_table(s, model, *v, shown);
  draw_object_hypotheses(model, *v);
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginGroup();
  if (shown) {
    const auto parts_db = model.parts_run().part_database();
    const int part = shown->matches[static_cast<std::size_t>(shown_match)].part;
    ImGui::Text("region %d, match %d: %s", shown_id, shown_match + 1,
                parts_db && part >= 0 && static_cast<std::size_t>(part) < parts_db->size()
                    ? parts_db->info[static_cast<std::size_t>(part)].name.c_str()
                    : "?");
    ImGui::SameLine();
    ImGui::TextColored(
        ImVec4(kMatchInputColour[0] / 255.f, kMatchInputColour[1] / 255.f, kMatchInputColour[2] / 255.f, 1),
        "input");
    ImGui::SameLine();
    ImGui::TextColored(
        ImVec4(kMatchPartColour[0] / 255.f, kMatchPartColour[1] / 255.f, kMatchPartColour[2] / 255.f, 1),
        "part");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(kMatchObjectColour[0] / 255.f, kMatchObjectColour[1] / 255.f,
                              kMatchObjectColour[2] / 255.f, 1),
                       "object");
  } else {
    ImGui::TextDisabled("no region has part matches at this step");
  }
  if (s.pending_camera) {
    s.view->set_camera(*s.pending_camera);
    s.pending_camera.reset();
    s.camera_set = true;
  } else if (!s.camera_set && shown) {
    s.view->reset_camera();
    s.camera_set = true;
  }
  const ImVec2 area = ImGui::GetContentRegionAvail();
  s.view->show(area.x, area.y);
  ImGui::EndGroup();
}

nlohmann::json save_parts_settings(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<PartsPanelState>("parts");
  nlohmann::json j;
  j["region"] = s.region;
  j["match"] = s.match;
  j["point_size"] = s.point_size;
  if (s.view) {
    j["camera"] = to_json(s.view->camera());
    const ViewRect& r = s.view->last_rect();
    j["view_rect"] = {r.x, r.y, r.w, r.h};
  }
  return j;
}

void load_parts_settings(PanelContext& ctx, const nlohmann::json& j) {
  auto& s = ctx.ui.panel_state<PartsPanelState>("parts");
  if (j.contains("region") && j["region"].is_number_integer()) s.region = j["region"].get<int>();
  if (j.contains("match") && j["match"].is_number_integer()) s.match = j["match"].get<int>();
  if (j.contains("point_size") && j["point_size"].is_number()) s.point_size = j["point_size"].get<float>();
  if (j.contains("camera")) s.pending_camera = camera_from_json(j["camera"]);
}

}  // namespace haptoscope::widgets
