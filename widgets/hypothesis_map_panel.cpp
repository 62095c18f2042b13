// Hypothesis Map panel (issue 5 §2; thesis Fig. 6.27; METHOD.md §7): for the movable method, the map
// PC^k_cum,t carried by the shown hypothesis (the selection, else the top-1) beside the naive
// concatenation of the measurements (the cumulative contact cloud, coloured by acquisition step),
// which smears when the object moves. Both views share one camera. A run served from the results
// cache holds no maps: the shown one is rebuilt (engine::rebuild_movable_map) once per snapshot and
// hypothesis. Other methods keep one shared cloud: the panel says so.

#include <imgui.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/engine/movable_maps.hpp"
#include "widgets/panel.hpp"
#include "widgets/point_layer.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {

namespace {

constexpr Rgb kMapColour{255, 170, 70};      // the hypothesis's map
constexpr Rgb kObjectColour{120, 130, 150};  // the hypothesis's object at its pose (context)

struct HypothesisMapState {
  std::unique_ptr<VtkView> map_view, naive_view;
  std::unique_ptr<PointLayer> map, object, naive;
  std::shared_ptr<const engine::StepResult> built_for;
  std::int64_t built_id = -2;
  std::size_t map_points = 0, naive_points = 0;
  bool map_rebuilt = false;  // the map came from rebuild_movable_map (cached run)
  bool camera_set = false;
  std::array<double, 6> bounds{-0.1, 0.1, -0.1, 0.1, -0.1, 0.1};
  bool show_object = true;
  bool shown_views = false;  // the last frame drew the two views (recipes, tests)
  std::optional<CameraSettings> pending_camera;
};

const recognition::TrackedHypothesis* shown_hypothesis(const ViewerModel& model) {
  if (const auto* h = model.selected_hypothesis()) return h;
  const auto& snap = model.current();
  return snap && !snap->hypotheses.empty() ? &snap->hypotheses.front() : nullptr;
}

void create_views(HypothesisMapState& s) {
  s.map_view = std::make_unique<VtkView>();
  s.naive_view = std::make_unique<VtkView>();
  s.object = std::make_unique<PointLayer>(s.map_view->renderer());
  s.map = std::make_unique<PointLayer>(s.map_view->renderer());
  s.naive = std::make_unique<PointLayer>(s.naive_view->renderer());
}

void rebuild(HypothesisMapState& s, const ViewerModel& model) {
  const auto& snap = model.current();
  const auto* h = shown_hypothesis(model);
  s.built_for = snap;
  s.built_id = h ? h->hypothesis.id : -1;
  const geometry::Cloud none;
  geometry::Cloud map = h ? h->map : none;
  s.map_rebuilt = h && map.empty() && model.session();
  if (s.map_rebuilt) map = engine::rebuild_movable_map(*model.session(), model.params(), *h, snap->step);
  s.map->set_points(map, {}, kMapColour);
  const database::Database* db = model.database();
  if (h && db && h->hypothesis.object >= 0 &&
      static_cast<std::size_t>(h->hypothesis.object) < db->objects.size())
    s.object->set_points(db->objects[static_cast<std::size_t>(h->hypothesis.object)].model.fine_points, {},
                         kObjectColour, h->hypothesis.T_world_object);
  else
    s.object->set_points(none, {}, {});
  std::vector<Rgb> colours;
  const double last = std::max(1, snap->steps - 1);
  for (std::size_t i = 0; i < snap->cumulative_cloud.size(); ++i)
    colours.push_back(viridis((i < snap->acquired_step.size() ? snap->acquired_step[i] : 0) / last));
  s.naive->set_points(snap->cumulative_cloud, colours, {});
  s.map_points = s.map->size();
  s.naive_points = s.naive->size();
  // The union box of what both views show (world frame), for their shared camera.
  s.bounds = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  const auto grow = [&](const geometry::Cloud& cloud, const geometry::Pose& T) {
    for (const auto& p : cloud) {
      const Eigen::Vector3d w = T * p;
      for (int i = 0; i < 3; ++i) {
        s.bounds[2 * i] = std::min(s.bounds[2 * i], w[i]);
        s.bounds[2 * i + 1] = std::max(s.bounds[2 * i + 1], w[i]);
      }
    }
  };
  grow(snap->cumulative_cloud, geometry::Pose::Identity());
  grow(map, geometry::Pose::Identity());
  if (h && db && h->hypothesis.object >= 0 &&
      static_cast<std::size_t>(h->hypothesis.object) < db->objects.size())
    grow(db->objects[static_cast<std::size_t>(h->hypothesis.object)].model.fine_points,
         h->hypothesis.T_world_object);
  if (s.bounds[0] > s.bounds[1]) s.bounds = {-0.1, 0.1, -0.1, 0.1, -0.1, 0.1};
}

void caption(const ImVec2& at, float width, const char* text) {  // clipped to its view
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(at, ImVec2(at.x + width - 4, at.y + ImGui::GetFontSize() * 2), true);
  dl->AddText(ImVec2(at.x + 6, at.y + 4), IM_COL32(225, 225, 225, 255), text);
  dl->PopClipRect();
}

}  // namespace

void draw_hypothesis_map_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<HypothesisMapState>("hypothesis_map");
  s.shown_views = false;
  const auto& snap = ctx.model.current();
  if (!snap) {
    ImGui::TextDisabled(ctx.model.database() ? "step not computed yet" : "no results: open a database");
    return;
  }
  if (ctx.model.method() != recognition::Method::bricpsf_movable) {
    ImGui::TextWrapped(
        "Per-hypothesis maps belong to the movable method (bricpsf-movable, METHOD.md §7): each hypothesis "
        "carries its own map of the object, moved with its motion estimate. This run uses %s, whose "
        "hypotheses all share the cumulative contact cloud shown in the 3-D Scene.",
        recognition::to_string(ctx.model.method()));
    ImGui::TextDisabled(
        "Choose bricpsf-movable in Parameters (for a session recorded with a movable object).");
    return;
  }
  if (!s.map_view) create_views(s);
  const auto* h = shown_hypothesis(ctx.model);
  if (s.built_for != snap || s.built_id != (h ? h->hypothesis.id : -1)) rebuild(s, ctx.model);
  const float point = 4.0f * ctx.ui.scale;
  s.map->set_style(point, 1.0f, true);
  s.object->set_style(std::max(1.0f, point * 0.4f), 0.6f, false);
  s.object->set_visible(s.show_object);
  s.naive->set_style(point, 1.0f, true);

  ImGui::Checkbox("object at its pose", &s.show_object);
  ImGui::SameLine();
  if (ImGui::Button("reset view")) s.camera_set = false;
  ImGui::SameLine();
  ImGui::TextDisabled(
      "left: the map hypothesis %lld carries; right: all measurements concatenated (one camera)",
      static_cast<long long>(h ? h->hypothesis.id : -1));
  if (s.pending_camera) {
    s.naive_view->set_camera(*s.pending_camera);
    s.map_view->set_camera(*s.pending_camera);
    s.pending_camera.reset();
    s.camera_set = true;
  } else if (!s.camera_set && s.naive_points + s.map_points > 0) {
    s.map_view->reset_camera(s.bounds);  // one camera framing both clouds (and the object)
    s.naive_view->set_camera(s.map_view->camera());
    s.camera_set = true;
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = 4.0f * ctx.ui.scale;
  const float w = std::floor((avail.x - gap) * 0.5f);
  if (w < 1.0f || avail.y < 1.0f) return;
  // One camera: whichever view the mouse moved this frame leads.
  const CameraSettings before = s.map_view->camera();
  const ImVec2 left = ImGui::GetCursorScreenPos();
  ImGui::PushID("map");
  s.map_view->show(w, avail.y);
  ImGui::PopID();
  const bool map_moved = to_json(s.map_view->camera()) != to_json(before);
  if (map_moved) s.naive_view->set_camera(s.map_view->camera());
  ImGui::SameLine(0.0f, gap);
  const ImVec2 right = ImGui::GetCursorScreenPos();
  const CameraSettings naive_before = s.naive_view->camera();
  ImGui::PushID("naive");
  s.naive_view->show(w, avail.y);
  ImGui::PopID();
  if (to_json(s.naive_view->camera()) != to_json(naive_before))
    s.map_view->set_camera(s.naive_view->camera());
  s.shown_views = true;

  char text[160];
  const std::string name = [&] {
    const int rank = ctx.model.selected_rank() >= 0 ? ctx.model.selected_rank() : 0;
    return static_cast<std::size_t>(rank) < snap->object_names.size()
               ? snap->object_names[static_cast<std::size_t>(rank)]
               : std::string("-");
  }();
  std::snprintf(text, sizeof(text), "map of hypothesis %lld (%s): %zu points%s",
                static_cast<long long>(h ? h->hypothesis.id : -1), name.c_str(), s.map_points,
                s.map_rebuilt ? " (rebuilt: cached run)" : "");
  caption(left, w, h ? text : "no hypothesis at this step");
  std::snprintf(text, sizeof(text), "naive concatenation, steps 0..%d: %zu points", snap->step,
                s.naive_points);
  caption(right, w, text);
}

nlohmann::json save_hypothesis_map_settings(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<HypothesisMapState>("hypothesis_map");
  nlohmann::json j;
  j["show_object"] = s.show_object;
  j["views"] = s.shown_views;
  if (s.shown_views) {
    const ViewRect& a = s.map_view->last_rect();
    const ViewRect& b = s.naive_view->last_rect();
    j["map_rect"] = {a.x, a.y, a.w, a.h};
    j["naive_rect"] = {b.x, b.y, b.w, b.h};
    j["camera"] = to_json(s.map_view->camera());
    j["map_points"] = s.map_points;
    j["naive_points"] = s.naive_points;
  }
  return j;
}

void load_hypothesis_map_settings(PanelContext& ctx, const nlohmann::json& j) {
  auto& s = ctx.ui.panel_state<HypothesisMapState>("hypothesis_map");
  if (j.contains("show_object") && j["show_object"].is_boolean())
    s.show_object = j["show_object"].get<bool>();
  if (j.contains("camera")) s.pending_camera = camera_from_json(j["camera"]);
}

}  // namespace haptoscope::widgets
