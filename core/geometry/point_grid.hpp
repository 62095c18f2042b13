#pragma once
// Uniform bucket grid over a cloud: the indices of the points near a sphere, in ascending order.
// Recognition uses it to visit only the free-space points near a hypothesis' object (the others
// provably add nothing to Eq 5.3, see recognition::evaluate), in the cloud's own order so that sums
// over the visited points are bit-identical to sums over all points.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::geometry {

class PointGrid {
 public:
  PointGrid() = default;  // empty: every query returns nothing
  // Cells of side `cell` (m, > 0) over the cloud's bounding box. Non-finite points are left out.
  // The points are not copied: `points` must outlive the grid.
  PointGrid(std::span<const Vec3> points, double cell);

  // The indices of the points with |p - centre| <= radius, ascending. `out` is cleared first.
  void candidates(const Vec3& centre, double radius, std::vector<int>& out) const;

  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] std::span<const Vec3> points() const { return points_; }

 private:
  std::span<const Vec3> points_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  double cell_ = 1.0;
  std::vector<int> cell_start_;  // CSR: the points of cell c are indices_[cell_start_[c], cell_start_[c+1])
  std::vector<int> indices_;     // ascending within each cell
};

}  // namespace haptoscope::geometry
