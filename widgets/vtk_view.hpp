#pragma once
// A VTK 3-D view drawn into a texture and shown as an ImGui image (DESIGN.md "Rendering"): a
// vtkGenericOpenGLRenderWindow on the provider's current context renders into its own offscreen
// framebuffer (no blit, no multisampling); an invisible button over the image takes the mouse
// (left drag orbits, right/middle drag pans, wheel zooms) so that dragging does not move the window.
// The view renders again only when what it shows changed (camera, size, props, their properties or
// data: VTK modification times); otherwise the last image is drawn again.

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

class vtkRenderer;

namespace haptoscope::widgets {

struct CameraSettings {
  std::array<double, 3> position{0, 0, 1}, focal_point{0, 0, 0}, view_up{0, 1, 0};
  double view_angle = 30.0;  // degrees, vertical
};
[[nodiscard]] nlohmann::json to_json(const CameraSettings& camera);
[[nodiscard]] CameraSettings camera_from_json(const nlohmann::json& j);  // missing keys keep defaults

struct ViewRect {  // where the image was drawn, in display pixels (top-left origin)
  float x = 0, y = 0, w = 0, h = 0;
};

class VtkView {
 public:
  VtkView();
  ~VtkView();  // releases the GL resources: the provider's context must still be current
  VtkView(const VtkView&) = delete;
  VtkView& operator=(const VtkView&) = delete;

  [[nodiscard]] vtkRenderer* renderer();
  // Handles the mouse over the area, renders at width x height pixels and draws the image at the
  // ImGui cursor. A size below 1 pixel draws nothing.
  void show(float width, float height);
  void reset_camera();  // fits the visible props, looking down -y with z up
  // As reset_camera(), fitting the box {xmin, xmax, ymin, ymax, zmin, zmax} instead (views that share a
  // camera).
  void reset_camera(const std::array<double, 6>& bounds);
  void view_along(int axis, bool negative);  // 0 x, 1 y, 2 z: look at the props along that axis
  [[nodiscard]] CameraSettings camera() const;
  void set_camera(const CameraSettings& camera);
  [[nodiscard]] const ViewRect& last_rect() const { return rect_; }
  [[nodiscard]] std::uint64_t renders()
      const;  // VTK renders so far (frames that reused the image do not count)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ViewRect rect_;
};

}  // namespace haptoscope::widgets
