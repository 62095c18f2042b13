// Annotations panel, "Ground truth": the object (one of the database's), the pose of the current
// step (annotated, else recorded) edited as translation in mm and XYZ fixed-axis rotation in degrees,
// "accept hypothesis k as ground truth" from the selected hypothesis (the top-1 when none is
// selected), and "propagate to later steps" for static objects.

#include <imgui.h>

#include <cmath>
#include <optional>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct GroundTruthState {
  int loaded_step = -1;
  geometry::Pose loaded_pose = geometry::Pose::Identity();
  float t_mm[3] = {0, 0, 0};
  float r_deg[3] = {0, 0, 0};
};

constexpr double kRadToDeg = 180.0 / M_PI;

// The pose shown for `step`: the annotated one, else the recorded ground truth, else none.
std::optional<geometry::Pose> shown_pose(const ViewerModel& model, int step, const char*& source) {
  const auto& a = model.annotations()->annotations();
  if (auto it = a.ground_truth_poses.find(step); it != a.ground_truth_poses.end()) {
    source = "annotated";
    return it->second;
  }
  const session::Session& s = *model.session();
  if (s.has_ground_truth && step < static_cast<int>(s.ground_truth.T_world_object.size())) {
    source = "recorded";
    return s.ground_truth.T_world_object[static_cast<std::size_t>(step)];
  }
  source = "none";
  return std::nullopt;
}

void load_pose(GroundTruthState& st, int step, const geometry::Pose& T) {
  st.loaded_step = step;
  st.loaded_pose = T;
  for (int i = 0; i < 3; ++i) st.t_mm[i] = static_cast<float>(T.translation()[i] * 1000.0);
  // R = Rz(rz) Ry(ry) Rx(rx) (geometry::pose_from_xyz_rpy): eulerAngles(2, 1, 0) = (rz, ry, rx).
  const Eigen::Vector3d zyx = T.rotation().eulerAngles(2, 1, 0);
  st.r_deg[0] = static_cast<float>(zyx[2] * kRadToDeg);
  st.r_deg[1] = static_cast<float>(zyx[1] * kRadToDeg);
  st.r_deg[2] = static_cast<float>(zyx[0] * kRadToDeg);
}

geometry::Pose edited_pose(const GroundTruthState& st) {
  return geometry::pose_from_xyz_rpy(st.t_mm[0] / 1000.0, st.t_mm[1] / 1000.0, st.t_mm[2] / 1000.0,
                                     st.r_deg[0] / kRadToDeg, st.r_deg[1] / kRadToDeg,
                                     st.r_deg[2] / kRadToDeg);
}

annotation::Edit set_object_only(const std::optional<std::string>& object) {
  annotation::Edit e;
  e.description = object ? "ground truth object " + *object : "clear the ground truth object";
  annotation::Change c;
  c.key.table = annotation::Table::ground_truth_object;
  if (object) c.after = annotation::Value{*object, geometry::Pose::Identity(), {}};
  e.changes.push_back(std::move(c));
  return e;
}

void draw_object_combo(PanelContext& ctx) {
  const auto& a = ctx.model.annotations()->annotations();
  const database::Database* db = ctx.model.database();
  const std::string current = a.ground_truth_object.value_or("");
  const std::string recorded =
      ctx.model.session()->has_ground_truth ? ctx.model.session()->ground_truth.object : "";
  const std::string preview = !current.empty()    ? current
                              : !recorded.empty() ? recorded + " (recorded)"
                                                  : "(none)";
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 14);
  if (ImGui::BeginCombo("object", preview.c_str())) {
    if (ImGui::Selectable("(none: the recorded ground truth)", current.empty()) && !current.empty() &&
        a.ground_truth_poses.empty())
      apply_annotation_edit(ctx, set_object_only(std::nullopt));
    if (db)
      for (const auto& object : db->objects)
        if (ImGui::Selectable(object.info.name.c_str(), object.info.name == current) &&
            object.info.name != current)
          apply_annotation_edit(ctx, set_object_only(object.info.name));
    ImGui::EndCombo();
  }
  note_item("annotations.object");
  if (!db) ImGui::TextDisabled("open a database to choose among its objects");
}

void draw_accept(PanelContext& ctx, GroundTruthState& st, bool propagate) {
  const auto& snap = ctx.model.current();
  if (!snap || snap->hypotheses.empty()) {
    ImGui::TextDisabled("no hypotheses at this step yet");
    return;
  }
  int rank = ctx.model.selected_rank();
  const bool selected = rank >= 0;
  if (!selected) rank = 0;
  const auto& h = snap->hypotheses[static_cast<std::size_t>(rank)].hypothesis;
  const std::string object = rank < static_cast<int>(snap->object_names.size())
                                 ? snap->object_names[static_cast<std::size_t>(rank)]
                                 : "";
  const std::string label =
      "Accept hypothesis " + std::to_string(rank + 1) + " (" + object + ") as ground truth";
  if (ImGui::Button(label.c_str()) && !object.empty()) {
    apply_annotation_edit(ctx, annotation::accept_hypothesis(ctx.model.step(), rank + 1, object,
                                                             h.T_world_object, propagate, ctx.model.steps()));
    st.loaded_step = -1;  // reload the fields from the new pose
  }
  note_item("annotations.accept");
  ImGui::SameLine();
  ImGui::TextDisabled(selected ? "(the selected hypothesis)" : "(the top-1; select one in Hypotheses)");
}

}  // namespace

void draw_annotation_ground_truth(PanelContext& ctx) {
  auto& st = ctx.ui.panel_state<GroundTruthState>("annotations.ground_truth");
  const int step = ctx.model.step();
  draw_object_combo(ctx);

  const char* source = "none";
  const std::optional<geometry::Pose> pose = shown_pose(ctx.model, step, source);
  if (pose && (st.loaded_step != step || !pose->isApprox(st.loaded_pose, 1e-12))) load_pose(st, step, *pose);
  if (!pose && st.loaded_step != step) load_pose(st, step, geometry::Pose::Identity());
  ImGui::Text("pose of step %d (%s)", step, source);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 16);
  ImGui::InputFloat3("translation mm", st.t_mm, "%.2f");
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 16);
  ImGui::InputFloat3("rotation deg (x y z)", st.r_deg, "%.2f");
  bool propagate = propagate_ground_truth(ctx);
  if (ImGui::Checkbox("propagate to later steps (static object)", &propagate))
    annotation_modes(ctx.ui).propagate = propagate;
  note_item("annotations.propagate");

  const auto& a = ctx.model.annotations()->annotations();
  const std::optional<std::string> object = a.ground_truth_object ? a.ground_truth_object
                                            : ctx.model.session()->has_ground_truth
                                                ? std::optional(ctx.model.session()->ground_truth.object)
                                                : std::nullopt;
  ImGui::BeginDisabled(!object);
  if (ImGui::Button("Set pose")) {
    apply_annotation_edit(ctx,
                          annotation::set_ground_truth(a.ground_truth_object ? std::nullopt : object, step,
                                                       edited_pose(st), propagate, ctx.model.steps()));
    st.loaded_step = -1;
  }
  note_item("annotations.set_pose");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!a.ground_truth_poses.contains(step));
  if (ImGui::Button("Use the recorded pose")) {
    annotation::Edit e;
    e.description = "clear the ground-truth pose of step " + std::to_string(step);
    annotation::Change c;
    c.key.table = annotation::Table::ground_truth_pose;
    c.key.step = step;
    e.changes.push_back(std::move(c));
    if (a.ground_truth_poses.size() == 1 && ctx.model.session()->has_ground_truth &&
        a.ground_truth_object == ctx.model.session()->ground_truth.object) {
      annotation::Change o;  // the last annotated pose gone: the recorded object again
      o.key.table = annotation::Table::ground_truth_object;
      e.changes.push_back(std::move(o));
    }
    apply_annotation_edit(ctx, std::move(e));
    st.loaded_step = -1;
  }
  ImGui::EndDisabled();
  if (!object) ImGui::TextDisabled("choose the object first");
  draw_accept(ctx, st, propagate);
}

}  // namespace haptoscope::widgets
