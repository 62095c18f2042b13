// 3-D Scene panel: the cumulative contact cloud coloured by acquisition step with the current step's
// points highlighted, the free-space cloud (toggle, opacity), the selected hypothesis's object at its
// pose (top-1 when nothing is selected) and the ground-truth object as a ghost.

#include <imgui.h>
#include <vtkRenderer.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "widgets/contact_layer.hpp"
#include "widgets/ground_truth_gizmo.hpp"
#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"
#include "widgets/parts_scene_layer.hpp"
#include "widgets/point_layer.hpp"
#include "widgets/scene_detail.hpp"
#include "widgets/scene_edges_layer.hpp"
#include "widgets/scene_object_layers.hpp"
#include "widgets/slider_fit.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {

namespace {

struct SceneLayers {
  bool contacts = true;
  bool current_step = true;
  bool free_space = false;
  bool hypothesis = true;
  bool hypothesis_points = false;  // the object's points (shown anyway while its mesh is unavailable)
  bool ground_truth = false;
  bool colour_by_height = false;  // contacts coloured by height z (else by acquisition step)
  float free_opacity = 0.35f;
  float point_size = 5.0f;      // pixels at scale 1
  SceneSurfaceOptions surface;  // object mesh, ghost mesh, pads (scene_object_layers.hpp)
};

// Where the last frame drew a slider (pixels), with its text's width, for figure recipes: a test checks
// that the text fits the frame and the frame fits the panel.
struct DrawnSlider {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float text_width = 0, frame_padding = 0;
  float content_right = 0;  // the window's content region right edge
};

struct ScenePanelState {
  std::unique_ptr<VtkView> view;
  std::unique_ptr<ContactLayer> contacts;  // older contacts, updated in place (contact_layer.hpp)
  std::unique_ptr<PointLayer> current, free_space, hypothesis, truth;
  std::unique_ptr<PartsSceneLayer> regions;             // recognition by parts (parts_scene_layer.hpp)
  std::unique_ptr<SceneEdgesLayer> edges;               // cumulative 3-D edges (scene_edges_layer.hpp)
  std::shared_ptr<const engine::StepResult> built_for;  // the snapshot the layers show
  std::int64_t built_selection = -2;
  std::uint64_t built_truth = 0;  // ViewerModel::ground_truth_revision the layers show
  std::unique_ptr<SceneObjectLayers> surfaces;
  bool surfaces_complete = true;      // false while a mesh loads: rebuild on a later frame
  SceneSurfaceOptions built_surface;  // the options the surfaces were built with
  bool camera_set = false;
  std::optional<CameraSettings> pending_camera;  // from a recipe, applied on the next frame
  std::optional<bool> pending_edges;             // from a recipe, applied once the edge layer exists
  bool built_by_height = false;                  // the contacts' colour mode the layers were built with
  bool built_points = false;                     // the hypothesis's points were coloured (shown)
  SceneDetail detail;  // older contacts drawn (a streaming re-run: scene_detail.hpp)
  SceneLayers layers;
  std::optional<DrawnSlider> opacity_slider;  // the free-space opacity slider as drawn (figure recipes)
};

void create_view(ScenePanelState& s) {
  s.view = std::make_unique<VtkView>();
  vtkRenderer* r = s.view->renderer();
  s.edges = std::make_unique<SceneEdgesLayer>(r);
  s.regions = std::make_unique<PartsSceneLayer>(r);
  s.surfaces = std::make_unique<SceneObjectLayers>(r);
  s.free_space = std::make_unique<PointLayer>(r);
  s.truth = std::make_unique<PointLayer>(r);
  s.hypothesis = std::make_unique<PointLayer>(r);
  s.contacts = std::make_unique<ContactLayer>(r);
  s.current = std::make_unique<PointLayer>(r);
}

// The hypothesis the scene shows: the selection, else the top-1.
const recognition::TrackedHypothesis* shown_hypothesis(const ViewerModel& model) {
  if (const auto* h = model.selected_hypothesis()) return h;
  const auto& snap = model.current();
  return snap && !snap->hypotheses.empty() ? &snap->hypotheses.front() : nullptr;
}

// Whether the shown hypothesis's points are drawn: asked for, or standing in for a missing mesh.
bool hypothesis_points_shown(const ScenePanelState& s) {
  const SceneLayers& l = s.layers;
  return l.hypothesis && (l.hypothesis_points || (l.surface.mesh && !s.surfaces->has_hypothesis()));
}

void rebuild_layers(ScenePanelState& s, const ViewerModel& model, bool wait_for_meshes,
                    const SceneDetail& detail) {
  const auto& snap = model.current();
  s.detail = detail;
  s.built_for = snap;
  s.built_selection = model.selected_id();
  s.built_truth = model.ground_truth_revision();
  s.built_surface = s.layers.surface;
  s.built_by_height = s.layers.colour_by_height;
  const geometry::Cloud none;
  // One k-d tree over the contacts for every residual colouring: the snapshot's (built in the worker).
  const ContactTree contacts(snap ? snap->cumulative_cloud : none, snap ? snap->contact_tree.get() : nullptr);
  s.surfaces_complete =
      s.surfaces->rebuild(model, shown_hypothesis(model), s.layers.surface, wait_for_meshes, contacts);
  if (!snap) {
    for (PointLayer* l : {s.current.get(), s.free_space.get(), s.hypothesis.get(), s.truth.get()})
      l->set_points(none, {}, {});
    s.contacts->clear();
    s.built_points = false;
    return;
  }
  // Contacts: older points coloured by acquisition step (or by height over the cloud's z range),
  // updated in place (contact_layer.hpp); this step's points apart (highlighted).
  const ContactSplit split = s.contacts->update(*snap, s.layers.colour_by_height, detail.older_stride);
  geometry::Cloud newest;
  newest.reserve(split.current.size());
  for (const std::size_t i : split.current) newest.push_back(snap->cumulative_cloud[i]);
  s.current->set_points(newest, {}, kCurrentStepColour);
  s.free_space->set_points(snap->free_space_cloud, {}, kFreeSpaceColour);

  const database::Database* db = model.database();
  const auto* h = shown_hypothesis(model);
  s.built_points = hypothesis_points_shown(s);  // hidden points are not coloured (a rebuild shows them)
  if (s.built_points && db && h && h->hypothesis.object >= 0 &&
      static_cast<std::size_t>(h->hypothesis.object) < db->objects.size()) {
    const auto& points = db->objects[static_cast<std::size_t>(h->hypothesis.object)].model.fine_points;
    geometry::Cloud world(points.size());  // coloured by residual distance to the contacts, as the mesh
    for (std::size_t i = 0; i < points.size(); ++i) world[i] = h->hypothesis.T_world_object * points[i];
    s.hypothesis->set_points(world,
                             residual_colours(world, contacts, 1e-3 * s.layers.surface.residual_range_mm),
                             kHypothesisColour);
  } else
    s.hypothesis->set_points(none, {}, {});

  const session::GroundTruth* truth = model.ground_truth();  // annotated over recorded (issue 7)
  std::optional<std::size_t> truth_object;
  if (db && truth) truth_object = db->find(truth->object);
  if (truth_object && static_cast<std::size_t>(snap->step) < truth->T_world_object.size())
    s.truth->set_points(db->objects[*truth_object].model.fine_points, {}, kGroundTruthColour,
                        truth->T_world_object[static_cast<std::size_t>(snap->step)]);
  else
    s.truth->set_points(none, {}, {});
}

void apply_style(ScenePanelState& s, float scale) {
  const SceneLayers& l = s.layers;
  const float size = l.point_size * scale;
  s.contacts->set_style(size * s.detail.older_point_scale, 1.0f, true);
  s.current->set_style(size * 1.4f, 1.0f, true);
  s.free_space->set_style(size * 0.8f, l.free_opacity, false);
  s.hypothesis->set_style(std::max(1.0f, size * 0.5f), 0.85f, false);
  s.truth->set_style(std::max(1.0f, size * 0.5f), 0.25f, false);
  s.contacts->set_visible(l.contacts);
  s.current->set_visible(l.contacts && l.current_step);
  s.free_space->set_visible(l.free_space);
  s.hypothesis->set_visible(hypothesis_points_shown(s));
  s.truth->set_visible(l.ground_truth && !s.surfaces->has_ghost());  // points when there is no ghost mesh
  SceneSurfaceOptions surface = l.surface;
  surface.ghost = l.ground_truth;
  s.surfaces->apply_style(surface, l.hypothesis);
}

// The residual colour bar in the view's bottom-left corner.
void draw_residual_legend(ImVec2 corner, ImVec2 size, float range_mm) {
  const float font = ImGui::GetFontSize();
  if (size.x < font * 14 || size.y < font * 4) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p(corner.x + font * 0.5f, corner.y + size.y - font * 1.6f);
  const float w = font * 6, h = font * 0.6f;
  constexpr int kSegments = 24;
  for (int i = 0; i < kSegments; ++i) {
    const Rgb c = residual_colour((i + 0.5) / kSegments);
    dl->AddRectFilled(ImVec2(p.x + w * i / kSegments, p.y), ImVec2(p.x + w * (i + 1) / kSegments, p.y + h),
                      IM_COL32(c[0], c[1], c[2], 255));
  }
  char label[64];
  std::snprintf(label, sizeof(label), "0 .. %.0f mm to contacts", range_mm);
  dl->AddText(ImVec2(p.x + w + font * 0.4f, p.y + h * 0.5f - font * 0.5f), IM_COL32(220, 220, 220, 255),
              label);
}

// Toolbar layout: an item goes on the current row when it fits, else it starts the next row, so that a
// narrow panel keeps every toggle visible (nothing clipped at the right edge).
void next_in_row(float width) {
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width <= right) ImGui::SameLine();
}
float checkbox_width(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}
float button_width(const char* label) {
  return ImGui::CalcTextSize(label).x + 2.0f * ImGui::GetStyle().FramePadding.x;
}
void checkbox_in_row(const char* label, bool* value) {
  next_in_row(checkbox_width(label));
  ImGui::Checkbox(label, value);
}

void draw_toolbar(ScenePanelState& s) {
  SceneLayers& l = s.layers;
  const float font = ImGui::GetFontSize();
  ImGui::Checkbox("contacts", &l.contacts);
  next_in_row(font * 6);
  ImGui::SetNextItemWidth(font * 6);
  int colour_mode = l.colour_by_height ? 1 : 0;
  if (ImGui::Combo("##colour", &colour_mode, "by step\0by height\0")) l.colour_by_height = colour_mode == 1;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("contacts coloured (viridis) by acquisition step, or by height z (low dark)");
  checkbox_in_row("this step", &l.current_step);
  checkbox_in_row("free space", &l.free_space);
  note_item("scene.layer.free_space");  // scripted input (tests)
  s.opacity_slider.reset();
  if (l.free_space) {  // as wide as its text (a row of its own in a narrow panel; "0.35" when narrower)
    static constexpr const char* kFormats[] = {"opacity %.2f", "%.2f"};
    const float row = ImGui::GetWindowContentRegionMax().x - ImGui::GetWindowContentRegionMin().x;
    const float padding = ImGui::GetStyle().FramePadding.x;
    const SliderFit fit = fit_slider(kFormats, 1.0f, row, padding,
                                     [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; });
    next_in_row(fit.width);
    ImGui::SetNextItemWidth(fit.width);
    ImGui::SliderFloat("##opacity", &l.free_opacity, 0.05f, 1.0f, fit.format);
    note_item("scene.free_space.opacity");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("opacity of the free-space cloud");
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float content_right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    s.opacity_slider = DrawnSlider{a.x, a.y, b.x, b.y, fit.text_width, padding, content_right};
  }
  checkbox_in_row("hypothesis", &l.hypothesis);
  note_item("scene.layer.hypothesis");
  checkbox_in_row("ground truth", &l.ground_truth);
  checkbox_in_row("points", &l.hypothesis_points);
  checkbox_in_row("mesh", &l.surface.mesh);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "the hypothesis's object as a mesh, coloured by distance to the contacts (0 .. %.0f mm)",
        l.surface.residual_range_mm);
  checkbox_in_row("pads", &l.surface.pads);
  checkbox_in_row("pad images", &l.surface.pad_images);
  next_in_row(button_width("reset"));
  if (ImGui::Button("reset")) s.view->reset_camera();
  const char* labels[3] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis) {
    next_in_row(button_width(labels[axis]));
    if (ImGui::Button(labels[axis])) s.view->view_along(axis, ImGui::GetIO().KeyShift);
    note_item(std::string("scene.view.") + static_cast<char>('x' + axis));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("look along +%s (shift: -%s)", labels[axis], labels[axis]);
  }
}

// This frame's detail: a point budget for the older contacts while a run streams into a view that
// follows the newest step in the interactive viewer (scene_detail.hpp), else the full cloud.
SceneDetail frame_detail(const PanelContext& ctx) {
  const auto& snap = ctx.model.current();
  SceneDetailInput in;
  in.progressive = ctx.ui.progressive_scene;
  in.engine_running = ctx.model.engine_running();
  in.following = snap && ctx.model.step() + 1 == ctx.model.published();
  in.older_points = snap ? snap->cumulative_cloud.size() : 0;  // an upper bound: this step's points are apart
  return scene_detail(in);
}

}  // namespace

void draw_scene_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<ScenePanelState>("scene");
  if (!s.view) create_view(s);
  if (s.pending_edges) s.edges->set_shown(*s.pending_edges);
  s.pending_edges.reset();
  draw_toolbar(s);
  next_in_row(checkbox_width("edges"));
  s.edges->draw_toggle();
  const char* hint = "drag: orbit, right drag: pan, wheel: zoom";
  next_in_row(ImGui::CalcTextSize(hint).x);
  ImGui::TextDisabled("%s", hint);
  s.edges->update(ctx.model, s.layers.point_size * ctx.ui.scale);
  s.regions->draw_toggle(ctx.model);
  s.regions->update(ctx.model, s.layers.point_size * ctx.ui.scale);
  const SceneDetail detail = frame_detail(ctx);
  if (s.built_for != ctx.model.current() || s.built_selection != ctx.model.selected_id() ||
      s.built_truth != ctx.model.ground_truth_revision() || !s.surfaces_complete ||
      s.built_surface.pad_images != s.layers.surface.pad_images ||
      s.built_surface.residual_range_mm != s.layers.surface.residual_range_mm ||
      s.built_by_height != s.layers.colour_by_height || (hypothesis_points_shown(s) && !s.built_points) ||
      detail.older_stride != s.detail.older_stride)
    rebuild_layers(s, ctx.model, ctx.ui.headless, detail);
  apply_style(s, ctx.ui.scale);
  if (s.pending_camera) {
    s.view->set_camera(*s.pending_camera);
    s.pending_camera.reset();
    s.camera_set = true;
  } else if (!s.camera_set && s.built_for && !s.built_for->cumulative_cloud.empty()) {
    s.view->reset_camera();
    s.camera_set = true;
  }
  draw_ground_truth_gizmo_toolbar(ctx);  // issue 7: align the ground truth (ground_truth_gizmo.hpp)
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 corner = ImGui::GetCursorScreenPos();
  ground_truth_gizmo_input(ctx, s.view->camera(), corner, avail);  // before the view: handles take the mouse
  s.view->show(avail.x, avail.y);
  draw_ground_truth_gizmo(ctx, s.view->camera());
  if (s.layers.hypothesis && s.layers.surface.mesh && s.surfaces->has_hypothesis())
    draw_residual_legend(corner, avail, s.layers.surface.residual_range_mm);
  if (s.detail.reduced) {  // say so: the full cloud comes back when the run ends or the view stops following
    char note[96];
    std::snprintf(note, sizeof(note), "streaming: 1 in %zu older contacts drawn", s.detail.older_stride);
    const ImVec2 size = ImGui::CalcTextSize(note);
    ImGui::GetWindowDrawList()->AddText(ImVec2(corner.x + avail.x - size.x - 8, corner.y + 8),
                                        IM_COL32(220, 220, 220, 255), note);
  }
  if (!s.surfaces->status().empty() && ImGui::IsItemHovered())
    ImGui::SetTooltip("%s", s.surfaces->status().c_str());
  if (!ctx.model.current()) {
    const char* why = !ctx.model.session()    ? "no session open"
                      : !ctx.model.database() ? "no database open: no results"
                                              : "step not computed yet";
    ImGui::GetWindowDrawList()->AddText(ImVec2(corner.x + 8, corner.y + 8), IM_COL32(220, 220, 220, 255),
                                        why);
  }
}

nlohmann::json save_scene_settings(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<ScenePanelState>("scene");
  const SceneLayers& l = s.layers;
  nlohmann::json j;
  if (s.view) {
    j["camera"] = to_json(s.view->camera());
    const ViewRect& r = s.view->last_rect();
    j["view_rect"] = {r.x, r.y, r.w, r.h};
  }
  if (const auto& d = s.opacity_slider)  // what was drawn (not restored)
    j["opacity_slider"] = {{"rect", {d->x0, d->y0, d->x1, d->y1}},
                           {"text_width", d->text_width},
                           {"frame_padding", d->frame_padding},
                           {"content_right", d->content_right}};
  j["layers"] = {{"contacts", l.contacts},
                 {"current_step", l.current_step},
                 {"free_space", l.free_space},
                 {"hypothesis", l.hypothesis},
                 {"ground_truth", l.ground_truth},
                 {"colour_by", l.colour_by_height ? "height" : "step"},
                 {"edges", s.edges ? s.edges->shown() : s.pending_edges.value_or(false)},
                 {"free_opacity", l.free_opacity},
                 {"point_size", l.point_size},
                 {"mesh", l.surface.mesh},
                 {"hypothesis_points", l.hypothesis_points},
                 {"pads", l.surface.pads},
                 {"pad_images", l.surface.pad_images},
                 {"residual_range_mm", l.surface.residual_range_mm}};
  return j;
}

void load_scene_settings(PanelContext& ctx, const nlohmann::json& j) {
  auto& s = ctx.ui.panel_state<ScenePanelState>("scene");
  if (j.contains("camera")) s.pending_camera = camera_from_json(j["camera"]);
  if (!j.contains("layers") || !j["layers"].is_object()) return;
  const auto& l = j["layers"];
  auto flag = [&](const char* key, bool& out) {
    if (l.contains(key) && l[key].is_boolean()) out = l[key].get<bool>();
  };
  auto number = [&](const char* key, float& out) {
    if (l.contains(key) && l[key].is_number()) out = l[key].get<float>();
  };
  flag("contacts", s.layers.contacts);
  flag("current_step", s.layers.current_step);
  flag("free_space", s.layers.free_space);
  flag("hypothesis", s.layers.hypothesis);
  flag("ground_truth", s.layers.ground_truth);
  if (l.contains("colour_by") && l["colour_by"].is_string())
    s.layers.colour_by_height = l["colour_by"] == "height";
  if (l.contains("edges") && l["edges"].is_boolean()) {
    if (s.edges)
      s.edges->set_shown(l["edges"].get<bool>());
    else
      s.pending_edges = l["edges"].get<bool>();
  }
  number("free_opacity", s.layers.free_opacity);
  number("point_size", s.layers.point_size);
  flag("mesh", s.layers.surface.mesh);
  flag("hypothesis_points", s.layers.hypothesis_points);
  flag("pads", s.layers.surface.pads);
  flag("pad_images", s.layers.surface.pad_images);
  number("residual_range_mm", s.layers.surface.residual_range_mm);
}

}  // namespace haptoscope::widgets
