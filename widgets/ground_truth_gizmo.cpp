#include "widgets/ground_truth_gizmo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr float kAxisPixels = 80.0f;   // on-screen length of an axis seen side-on
constexpr float kRingShare = 0.65f;    // ring radius / axis length
constexpr float kTipRadius = 7.0f;     // handle tip (pixels at scale 1)
constexpr float kGrabDistance = 6.0f;  // how near a ring or shaft the pointer must be
constexpr int kRingSegments = 64;
constexpr const char* kAxisNames[3] = {"x", "y", "z"};
const ImU32 kAxisColours[3] = {IM_COL32(235, 70, 60, 255), IM_COL32(80, 200, 80, 255),
                               IM_COL32(70, 130, 255, 255)};

enum class HandleKind { translate, rotate };
struct Handle {
  HandleKind kind = HandleKind::translate;
  int axis = 0;
};

// Where the handles are on screen.
struct GizmoGeometry {
  ImVec2 origin, tips[3];
  std::array<std::array<ImVec2, kRingSegments>, 3> rings{};
  bool ring_visible[3] = {false, false, false};
  double L = 0.0;  // axis length in metres
};

std::optional<GizmoGeometry> geometry_of(const ViewProjection& project, const Eigen::Vector3d& O,
                                         float scale) {
  const auto o = project(O);
  if (!o) return std::nullopt;
  GizmoGeometry g;
  g.origin = *o;
  g.L = kAxisPixels * scale * project.depth(O) / project.focal_px;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    g.tips[i] = project(O + g.L * e).value_or(*o);
    const Eigen::Vector3d a = Eigen::Vector3d::Unit((i + 1) % 3), b = Eigen::Vector3d::Unit((i + 2) % 3);
    g.ring_visible[i] = true;
    for (int k = 0; k < kRingSegments; ++k) {
      const double t = 2 * M_PI * k / kRingSegments;
      const auto p = project(O + kRingShare * g.L * (std::cos(t) * a + std::sin(t) * b));
      g.ring_visible[i] = g.ring_visible[i] && p.has_value();
      g.rings[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = p.value_or(*o);
    }
  }
  return g;
}

struct GizmoState {
  bool enabled = false;
  // The drag in progress (handle >= 0).
  int handle = -1;  // index into handles(): 0-2 translate, 3-5 rotate
  int step = -1;
  geometry::Pose start = geometry::Pose::Identity(), preview = geometry::Pose::Identity();
  ImVec2 press;
  double swept = 0.0, last_angle = 0.0;  // rotate: screen angle swept around the centre
  std::string object;
  // The view rect of this frame (set by the input pass) and the handle under the pointer.
  bool valid = false;
  ImVec2 corner, size;
  int hover = -1;
  // Numeric fields.
  int fields_step = -1;
  geometry::Pose fields_pose = geometry::Pose::Identity();
  float t_mm[3] = {0, 0, 0}, r_deg[3] = {0, 0, 0};
};

GizmoState& state(PanelContext& ctx) { return ctx.ui.panel_state<GizmoState>("scene.gizmo"); }

Handle handle_of(int index) { return {index < 3 ? HandleKind::translate : HandleKind::rotate, index % 3}; }

float distance_to_segment(ImVec2 p, ImVec2 a, ImVec2 b) {
  const float vx = b.x - a.x, vy = b.y - a.y, wx = p.x - a.x, wy = p.y - a.y;
  const float len2 = vx * vx + vy * vy;
  const float t = len2 > 0 ? std::clamp((wx * vx + wy * vy) / len2, 0.0f, 1.0f) : 0.0f;
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

float distance_to_ring(ImVec2 p, const std::array<ImVec2, kRingSegments>& ring) {
  float d = std::numeric_limits<float>::max();
  for (std::size_t k = 0; k < ring.size(); ++k)
    d = std::min(d, distance_to_segment(p, ring[k], ring[(k + 1) % ring.size()]));
  return d;
}

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

bool editable(const ViewerModel& model) { return model.annotations() && !model.annotations()->read_only(); }

// The start of a pose for a session without ground truth: the contacts' centroid.
geometry::Pose contacts_centroid(const ViewerModel& model) {
  geometry::Pose T = geometry::Pose::Identity();
  const auto& snap = model.current();
  if (!snap || snap->cumulative_cloud.empty()) return T;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : snap->cumulative_cloud) c += p;
  T.translation() = c / static_cast<double>(snap->cumulative_cloud.size());
  return T;
}

void commit(PanelContext& ctx, const geometry::Pose& pose, const std::string& what) {
  const auto& a = ctx.model.annotations()->annotations();
  const auto shown = shown_ground_truth(ctx, ctx.model.step());
  if (!shown) return;
  const bool propagate = propagate_ground_truth(ctx);
  annotation::Edit e =
      annotation::set_ground_truth(a.ground_truth_object ? std::nullopt : std::optional(shown->object),
                                   ctx.model.step(), pose, propagate, ctx.model.steps());
  e.description =
      what + " at step " + std::to_string(ctx.model.step()) + (propagate ? " and later steps" : "");
  apply_annotation_edit(ctx, std::move(e));
}

void load_fields(GizmoState& st, int step, const geometry::Pose& T) {
  st.fields_step = step;
  st.fields_pose = T;
  for (int i = 0; i < 3; ++i) st.t_mm[i] = static_cast<float>(T.translation()[i] * 1000.0);
  const Eigen::Vector3d zyx = T.rotation().eulerAngles(2, 1, 0);  // R = Rz Ry Rx (pose_from_xyz_rpy)
  st.r_deg[0] = static_cast<float>(zyx[2] * kRadToDeg);
  st.r_deg[1] = static_cast<float>(zyx[1] * kRadToDeg);
  st.r_deg[2] = static_cast<float>(zyx[0] * kRadToDeg);
}

}  // namespace

ViewProjection::ViewProjection(const CameraSettings& c, ImVec2 corner, ImVec2 size) {
  eye = Eigen::Vector3d(c.position[0], c.position[1], c.position[2]);
  const Eigen::Vector3d focal(c.focal_point[0], c.focal_point[1], c.focal_point[2]);
  const Eigen::Vector3d view_up(c.view_up[0], c.view_up[1], c.view_up[2]);
  forward = (focal - eye).normalized();
  right = forward.cross(view_up).normalized();  // VTK: direction x view-up
  up = right.cross(forward);
  focal_px = 0.5 * size.y / std::tan(0.5 * c.view_angle / kRadToDeg);
  cx = corner.x + 0.5 * size.x;
  cy = corner.y + 0.5 * size.y;
}

std::optional<ImVec2> ViewProjection::operator()(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d v = p - eye;
  const double z = v.dot(forward);
  if (z <= 1e-9) return std::nullopt;
  return ImVec2(static_cast<float>(cx + focal_px * v.dot(right) / z),
                static_cast<float>(cy - focal_px * v.dot(up) / z));
}

std::optional<ShownGroundTruth> shown_ground_truth(PanelContext& ctx, int step) {
  const ViewerModel& model = ctx.model;
  const session::Session* session = model.session();
  if (!session || !model.annotations()) return std::nullopt;
  const auto& a = model.annotations()->annotations();
  ShownGroundTruth out;
  if (a.ground_truth_object)
    out.object = *a.ground_truth_object;
  else if (session->has_ground_truth)
    out.object = session->ground_truth.object;
  else
    return std::nullopt;
  const GizmoState& st = state(ctx);
  if (st.handle >= 0 && st.step == step) {
    out.pose = st.preview;
    out.source = "dragged";
  } else if (auto it = a.ground_truth_poses.find(step); it != a.ground_truth_poses.end()) {
    out.pose = it->second;
    out.source = "annotated";
  } else if (session->has_ground_truth &&
             step < static_cast<int>(session->ground_truth.T_world_object.size())) {
    out.pose = session->ground_truth.T_world_object[static_cast<std::size_t>(step)];
  } else {
    out.pose = contacts_centroid(model);
    out.source = "none";
  }
  return out;
}

void draw_ground_truth_gizmo_toolbar(PanelContext& ctx) {
  GizmoState& st = state(ctx);
  ImGui::Checkbox("align ground truth", &st.enabled);
  note_item("scene.gizmo");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "drag the arrows to move, the rings to turn the ground-truth object (one undo step per drag)");
  if (!st.enabled) return;
  const auto shown = shown_ground_truth(ctx, ctx.model.step());
  ImGui::SameLine();
  if (!shown) {
    ImGui::TextDisabled("choose the object first (Annotations > Ground truth)");
    return;
  }
  const int step = ctx.model.step();
  if (st.handle < 0 && (st.fields_step != step || !shown->pose.isApprox(st.fields_pose, 1e-12)))
    load_fields(st, step, shown->pose);
  ImGui::BeginDisabled(!editable(ctx.model));
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  ImGui::InputFloat3("mm##gizmo_t", st.t_mm, "%.1f");
  note_item("scene.gizmo.translation");
  const bool t_done = ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  ImGui::InputFloat3("deg (x y z)##gizmo_r", st.r_deg, "%.1f");
  note_item("scene.gizmo.rotation");
  const bool r_done = ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SameLine();
  bool propagate = propagate_ground_truth(ctx);
  if (ImGui::Checkbox("later steps", &propagate)) annotation_modes(ctx.ui).propagate = propagate;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::TextDisabled("%s %s", shown->object.c_str(), shown->source);
  if (t_done || r_done) {
    const geometry::Pose T = geometry::pose_from_xyz_rpy(st.t_mm[0] / 1000.0, st.t_mm[1] / 1000.0,
                                                         st.t_mm[2] / 1000.0, st.r_deg[0] / kRadToDeg,
                                                         st.r_deg[1] / kRadToDeg, st.r_deg[2] / kRadToDeg);
    if (!T.isApprox(shown->pose, 1e-12)) commit(ctx, T, "type the ground-truth pose");
    st.fields_step = -1;
  }
}

void ground_truth_gizmo_input(PanelContext& ctx, const CameraSettings& camera, ImVec2 corner, ImVec2 size) {
  GizmoState& st = state(ctx);
  st.valid = false;
  st.hover = -1;
  size = ImVec2(std::floor(size.x), std::floor(size.y));  // as VtkView::show
  if (!st.enabled || size.x < 1 || size.y < 1) return;
  const int step = ctx.model.step();
  if (st.handle >= 0 && st.step != step) st.handle = -1;  // the step changed under the drag
  const auto shown = shown_ground_truth(ctx, step);
  if (!shown) return;
  const ViewProjection project(camera, corner, size);
  const Eigen::Vector3d O = (st.handle >= 0 ? st.start : shown->pose).translation();
  const float scale = ctx.ui.scale;
  const auto geometry = geometry_of(project, O, scale);
  if (!geometry) return;
  const GizmoGeometry& g = *geometry;
  const ImVec2* o = &g.origin;
  const double L = g.L;
  st.valid = true;
  st.corner = corner;
  st.size = size;
  // Noted rects for input scripts: the tips, and the ring point farthest from the centre.
  const float r = kTipRadius * scale;
  for (int i = 0; i < 3; ++i) {
    note_rect(std::string("scene.gizmo.translate.") + kAxisNames[i],
              {g.tips[i].x - r, g.tips[i].y - r, g.tips[i].x + r, g.tips[i].y + r});
    const auto& ring = g.rings[static_cast<std::size_t>(i)];
    auto clearance = [&](ImVec2 p) {  // distance to the origin, the tips and the other rings
      float d = std::hypot(p.x - o->x, p.y - o->y);
      for (const ImVec2& t : g.tips) d = std::min(d, std::hypot(p.x - t.x, p.y - t.y));
      for (int j = 0; j < 3; ++j)
        if (j != i && g.ring_visible[j])
          d = std::min(d, distance_to_ring(p, g.rings[static_cast<std::size_t>(j)]));
      return d;
    };
    const auto far = std::max_element(ring.begin(), ring.end(),
                                      [&](ImVec2 p, ImVec2 q) { return clearance(p) < clearance(q); });
    note_rect(std::string("scene.gizmo.rotate.") + kAxisNames[i],
              {far->x - 2, far->y - 2, far->x + 2, far->y + 2});
  }

  // Which handle the pointer is over: tips first, then rings, then shafts.
  const ImVec2 m = ImGui::GetIO().MousePos;
  const bool inside =
      m.x >= corner.x && m.y >= corner.y && m.x < corner.x + size.x && m.y < corner.y + size.y;
  if (st.handle < 0 && inside && editable(ctx.model) && ImGui::IsWindowHovered()) {
    for (int i = 0; i < 3 && st.hover < 0; ++i)
      if (std::hypot(m.x - g.tips[i].x, m.y - g.tips[i].y) <= r + 2) st.hover = i;
    if (st.hover < 0) {  // the nearest ring within reach (where two rings cross, the nearer one)
      float nearest = kGrabDistance * scale;
      for (int i = 0; i < 3; ++i) {
        if (!g.ring_visible[i]) continue;
        const float d = distance_to_ring(m, g.rings[static_cast<std::size_t>(i)]);
        if (d <= nearest) {
          nearest = d;
          st.hover = 3 + i;
        }
      }
    }
    for (int i = 0; i < 3 && st.hover < 0; ++i)
      if (distance_to_segment(m, *o, g.tips[i]) <= kGrabDistance * scale) st.hover = i;
  }
  if (st.handle < 0 && st.hover < 0) return;

  // One invisible button over the view, submitted before the view's own: it takes the mouse.
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  ImGui::SetCursorScreenPos(corner);
  ImGui::InvisibleButton("##ground_truth_gizmo", size);
  ImGui::SetCursorScreenPos(cursor);
  if (ImGui::IsItemActivated() && st.hover >= 0) {
    st.handle = st.hover;
    st.step = step;
    st.start = st.preview = shown->pose;
    st.object = shown->object;
    st.press = m;
    st.swept = 0.0;
    st.last_angle = std::atan2(m.y - o->y, m.x - o->x);
  }
  if (st.handle < 0) return;
  const Handle h = handle_of(st.handle);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(h.axis);
  if (h.kind == HandleKind::translate) {
    // The pointer's move along the axis's screen direction moves the origin's image by as much: the
    // origin goes to the point of the axis line nearest to the ray through that pixel (exact under
    // perspective).
    const float sx = g.tips[h.axis].x - o->x, sy = g.tips[h.axis].y - o->y;
    const float len2 = sx * sx + sy * sy;
    double along = 0.0;
    if (len2 > 9.0f) {
      const double k = ((m.x - st.press.x) * sx + (m.y - st.press.y) * sy) / len2;
      const double qx = o->x + k * sx, qy = o->y + k * sy;
      const Eigen::Vector3d ray = (project.forward + (qx - project.cx) / project.focal_px * project.right -
                                   (qy - project.cy) / project.focal_px * project.up)
                                      .normalized();
      const Eigen::Vector3d w = O - project.eye;
      const double b = e.dot(ray), denom = 1.0 - b * b;
      if (denom > 1e-9) along = (b * ray.dot(w) - e.dot(w)) / denom;
    }
    (void)L;
    st.preview = st.start;
    st.preview.translation() += along * e;
  } else {
    const double angle = std::atan2(m.y - o->y, m.x - o->x);
    st.swept += wrap(angle - st.last_angle);
    st.last_angle = angle;
    // Screen angles grow clockwise (y down); seen from the axis's tip a positive turn is
    // anticlockwise, so the sign flips when the axis points at the camera.
    const double phi = e.dot(project.forward) < 0 ? -st.swept : st.swept;
    st.preview = st.start;
    st.preview.linear() = Eigen::AngleAxisd(phi, e).toRotationMatrix() * st.start.linear();
  }
  if (ImGui::IsItemDeactivated() || !ImGui::IsItemActive()) {
    const geometry::Pose done = st.preview;
    const geometry::Pose start = st.start;
    st.handle = -1;
    if (!done.isApprox(start, 1e-12)) {
      char what[96];
      if (h.kind == HandleKind::translate)
        std::snprintf(what, sizeof(what), "move the ground truth %+.1f mm along %s",
                      1000.0 * (done.translation() - start.translation()).dot(e), kAxisNames[h.axis]);
      else
        std::snprintf(
            what, sizeof(what), "turn the ground truth %+.1f deg about %s",
            kRadToDeg * Eigen::AngleAxisd(done.linear() * start.linear().transpose()).angle() *
                (Eigen::AngleAxisd(done.linear() * start.linear().transpose()).axis().dot(e) < 0 ? -1 : 1),
            kAxisNames[h.axis]);
      commit(ctx, done, what);
    }
  }
}

void draw_ground_truth_gizmo(PanelContext& ctx, const CameraSettings& camera) {
  GizmoState& st = state(ctx);
  if (!st.enabled || !st.valid) return;
  const auto shown = shown_ground_truth(ctx, ctx.model.step());
  if (!shown) return;
  const ViewProjection project(camera, st.corner, st.size);  // the camera the image was rendered with
  const float scale = ctx.ui.scale;
  const auto geometry = geometry_of(project, (st.handle >= 0 ? st.start : shown->pose).translation(), scale);
  if (!geometry) return;
  const GizmoGeometry& g = *geometry;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(st.corner, ImVec2(st.corner.x + st.size.x, st.corner.y + st.size.y), true);
  // The object's points at the shown pose (at most ~1500 of them).
  if (const database::Database* db = ctx.model.database())
    if (auto index = db->find(shown->object)) {
      const auto& points = db->objects[*index].model.fine_points;
      const std::size_t stride = std::max<std::size_t>(1, points.size() / 1500);
      const float half = std::max(1.0f, scale);
      for (std::size_t i = 0; i < points.size(); i += stride)
        if (auto p = project(shown->pose * points[i]))
          dl->AddRectFilled(ImVec2(p->x - half, p->y - half), ImVec2(p->x + half, p->y + half),
                            IM_COL32(255, 230, 120, 200));
    }
  // Rings, then shafts and tips; the active or hovered handle thicker and brighter.
  const int lit = st.handle >= 0 ? st.handle : st.hover;
  for (int i = 0; i < 3; ++i) {
    if (!g.ring_visible[i]) continue;
    const bool on = lit == 3 + i;
    dl->AddPolyline(g.rings[static_cast<std::size_t>(i)].data(), kRingSegments,
                    on ? IM_COL32(255, 255, 255, 255) : kAxisColours[i], ImDrawFlags_Closed,
                    (on ? 3.0f : 1.5f) * scale);
  }
  for (int i = 0; i < 3; ++i) {
    const bool on = lit == i;
    const ImU32 colour = on ? IM_COL32(255, 255, 255, 255) : kAxisColours[i];
    dl->AddLine(g.origin, g.tips[i], colour, (on ? 3.5f : 2.5f) * scale);
    dl->AddCircleFilled(g.tips[i], kTipRadius * scale, colour);
  }
  dl->AddCircleFilled(g.origin, 3.0f * scale, IM_COL32(255, 255, 255, 255));
  dl->PopClipRect();
}

}  // namespace haptoscope::widgets
