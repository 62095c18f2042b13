#pragma once
// The cumulative contact cloud PC_cum,t (METHOD.md §2, thesis §3.4): every step's contact points
// appended, then voxel-grid filtered, with the step each point was first acquired at.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::mapping {

// Decision (voxel merge): one point per occupied cube of side `leaf`, at the centroid of every raw
// point that ever fell into that cube; the cube keeps the earliest step that put a point there.
// This is exactly geometry::voxel_grid_filter over the union of all raw points so far (the thesis
// re-filters the already filtered cloud each step, which drifts towards centroids of centroids).
// Points are ordered by the step their voxel was created at (new voxels are appended), so indices of
// earlier points stay valid from step to step and acquired_step() is non-decreasing.
class ContactMap {
 public:
  explicit ContactMap(double leaf = 0.002);

  // Appends one step's world-frame contact points (non-finite points are ignored). Returns the
  // number of voxels the step created.
  int add(const geometry::Cloud& points, int step);
  // The same, with a unit surface normal and a patch-border flag per point (contact_normals.hpp;
  // sizes must match `points`, else std::invalid_argument). A voxel's normal is the normalised sum of
  // its points' normals; a voxel is on a patch border unless one of its points came from an interior
  // sensel (a border seen from one touch may be the middle of another). Points added by the overload
  // above count as border points without a normal.
  // With `point_index`, it receives per input point the index of the cumulative point it was fused
  // into (-1 for a non-finite point): what Tactile-Image features are fused into (Eq 9.1).
  int add(const geometry::Cloud& points, int step, const std::vector<Eigen::Vector3d>& normals,
          const std::vector<std::uint8_t>& border, std::vector<int>* point_index = nullptr);

  [[nodiscard]] const geometry::Cloud& cloud() const { return cloud_; }          // PC_cum,t
  [[nodiscard]] const std::vector<int>& acquired_step() const { return step_; }  // per point
  [[nodiscard]] std::size_t size() const { return cloud_.size(); }
  // Per point: unit normal (zero when none of its points had one) and 1 = patch border.
  [[nodiscard]] std::vector<Eigen::Vector3d> normals() const;
  [[nodiscard]] const std::vector<std::uint8_t>& boundary() const { return boundary_; }
  [[nodiscard]] double leaf() const { return leaf_; }
  [[nodiscard]] std::size_t raw_points() const { return raw_points_; }  // points before filtering

 private:
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const noexcept;
  };
  double leaf_;
  geometry::Cloud cloud_;
  std::vector<int> step_;
  std::vector<geometry::Vec3> sum_;
  std::vector<int> count_;
  std::vector<geometry::Vec3> normal_sum_;
  std::vector<std::uint8_t> boundary_;
  std::unordered_map<Eigen::Vector3i, int, KeyHash> index_;
  std::size_t raw_points_ = 0;
};

}  // namespace haptoscope::mapping
