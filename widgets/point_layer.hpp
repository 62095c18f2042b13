#pragma once
// One point-cloud layer of a VtkView: points with one colour each (or one colour for all), point
// size in pixels, opacity, visibility. set_points() replaces the data (call it when the snapshot
// changes, not every frame).

#include <memory>
#include <vector>

#include "core/geometry/pose.hpp"
#include "widgets/colormap.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

class PointLayer {
 public:
  explicit PointLayer(vtkRenderer* renderer);
  ~PointLayer();
  PointLayer(const PointLayer&) = delete;
  PointLayer& operator=(const PointLayer&) = delete;

  // colours: one per point, or empty to use `uniform`. T maps the points into the world.
  void set_points(const geometry::Cloud& points, const std::vector<Rgb>& colours, Rgb uniform,
                  const geometry::Pose& T = geometry::Pose::Identity());
  void set_style(float point_size, float opacity, bool spheres);
  void set_visible(bool visible);
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t size_ = 0;
};

}  // namespace haptoscope::widgets
