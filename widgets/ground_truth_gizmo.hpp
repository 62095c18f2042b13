#pragma once
// The ground-truth transform gizmo of the 3-D Scene (issue 7): with "align ground truth" on, the
// ground-truth object of the current step is drawn over the scene (its points, projected with the
// scene camera) with translate handles (arrows along world x, y, z) and rotate handles (rings about
// them). Dragging a handle moves or turns the object; releasing it is ONE undoable annotation edit
// (set_ground_truth, propagated to later steps for static objects). Numeric fields (mm, degrees)
// edit the same pose. Handles are ImGui overlay items submitted before the VTK view, so a drag on
// a handle never orbits the camera.
//
// scene_panel.cpp: draw_ground_truth_gizmo_toolbar() in the toolbar, ground_truth_gizmo_input()
// right before VtkView::show(), draw_ground_truth_gizmo() right after it.

#include <imgui.h>

#include <optional>
#include <string>

#include "core/geometry/pose.hpp"
#include "widgets/panel.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {

// The ground truth the scene shows at `step`: the pose being dragged, else the annotated pose, else
// the recorded one (object: annotated, else recorded). nullopt without a ground-truth object.
struct ShownGroundTruth {
  std::string object;
  geometry::Pose pose = geometry::Pose::Identity();
  const char* source = "recorded";  // "dragged", "annotated", "recorded", "none" (no pose yet)
};
[[nodiscard]] std::optional<ShownGroundTruth> shown_ground_truth(PanelContext& ctx, int step);

// The toggle ("scene.gizmo") and, when on, the pose fields ("scene.gizmo.translation", ".rotation").
void draw_ground_truth_gizmo_toolbar(PanelContext& ctx);
// The view will be drawn at `corner` with `size` pixels seen through `camera`. Handles are noted as
// "scene.gizmo.translate.x|y|z" (their tips) and "scene.gizmo.rotate.x|y|z" (a point on the ring).
void ground_truth_gizmo_input(PanelContext& ctx, const CameraSettings& camera, ImVec2 corner, ImVec2 size);
void draw_ground_truth_gizmo(PanelContext& ctx, const CameraSettings& camera);

// Pinhole projection of a VTK camera (perspective, vertical view angle) into a view rect.
struct ViewProjection {
  Eigen::Vector3d eye, forward, right, up;
  double focal_px = 1.0;  // (height / 2) / tan(view_angle / 2)
  double cx = 0, cy = 0;  // the rect's centre
  ViewProjection(const CameraSettings& camera, ImVec2 corner, ImVec2 size);
  [[nodiscard]] double depth(const Eigen::Vector3d& p) const { return (p - eye).dot(forward); }
  // Screen pixels (top-left origin); nullopt behind the camera.
  [[nodiscard]] std::optional<ImVec2> operator()(const Eigen::Vector3d& p) const;
};

}  // namespace haptoscope::widgets
