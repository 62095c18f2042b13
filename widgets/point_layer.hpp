#pragma once
// One point-cloud layer of a VtkView: points with one colour each (or one colour for all), point
// size in pixels, opacity, visibility. set_points() replaces the data (call it when the snapshot
// changes, not every frame); the layer keeps its VTK arrays and refills them in place.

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
  // As set_points(points, colours, uniform) with T = identity, but the first `keep` points and colours
  // are taken to be shown already (the caller knows they are unchanged): only the rest is written
  // (appending a step's points to a cloud). keep is clamped to the points shown and to points.size().
  void set_points_from(std::size_t keep, const geometry::Cloud& points, const std::vector<Rgb>& colours,
                       Rgb uniform);
  void set_style(float point_size, float opacity, bool spheres);
  void set_visible(bool visible);
  [[nodiscard]] std::size_t size() const { return size_; }
  // What the layer's VTK data holds (tests): point i in the world and its colour.
  [[nodiscard]] Eigen::Vector3d point(std::size_t i) const;
  [[nodiscard]] Rgb colour(std::size_t i) const;
  [[nodiscard]] std::size_t vertex_cells() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t size_ = 0;
};

}  // namespace haptoscope::widgets
