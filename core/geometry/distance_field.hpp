#pragma once
// Dense distance field: distance from any point to the nearest point of a cloud in O(1), by trilinear
// interpolation of a regular grid (recognition evaluates millions of such distances: Eq 4.1, Eq 5.3).
//
// Inside the box (the cloud's bounding box grown by `margin`) the node values are exact distances
// (k-d tree queries) clamped to max_distance and quantised to 16 bits. The distance function is
// 1-Lipschitz, so trilinear interpolation errs by at most the RMS distance from p to the cell corners
// weighted by the interpolation weights, which is <= resolution * sqrt(3) / 2; quantisation adds at
// most half a step (max_distance / 65535 / 2). See max_error_inside().
//
// Outside the box, with a = distance from p to the box and b = the (interpolated) value at the box
// point q nearest to p, the result is sqrt(a^2 + b^2): a LOWER bound of the true distance (every cloud
// point c lies inside the box, so the angle p-q-c is >= 90 degrees and |p - c|^2 >= a^2 + |q - c|^2).
// The true distance is <= a + b, so the lower bound undershoots by less than min(a, b). Since
// b >= margin, any threshold <= margin is decided exactly (e.g. Eq 5.3 with d_thresh <= margin).
// Callers that need exact values far away can test contains() and fall back to a KdTree.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::geometry {

struct DistanceFieldParams {
  double resolution = 0.002;   // grid spacing (m)
  double margin = 0.03;        // box = cloud bounding box grown by this on every side (m)
  double max_distance = 0.25;  // distances are stored clamped to this (m); keep >= d_outlier
  int threads = 0;             // build threads, 0 = hardware concurrency; the result does not depend on it
};

class DistanceField {
 public:
  static constexpr double kLevels = 65535.0;  // quantisation levels on [0, max_distance]

  DistanceField() = default;  // empty: distance() is +infinity everywhere
  // Exact distances at the grid nodes (k-d tree queries), then stored quantised. An empty cloud or
  // invalid params (resolution, max_distance <= 0, margin < 0) give an empty field.
  DistanceField(const Cloud& points, const DistanceFieldParams& params);
  DistanceField(const KdTree& tree, const DistanceFieldParams& params);  // reuses an existing tree

  // See the header comment. Inline: the evaluation calls it for every point of every hypothesis.
  [[nodiscard]] double distance(const Vec3& p) const;
  [[nodiscard]] bool contains(const Vec3& p) const;  // p inside the grid box (interpolated, not a bound)
  [[nodiscard]] bool empty() const { return values_.empty(); }

  [[nodiscard]] const DistanceFieldParams& params() const { return params_; }
  [[nodiscard]] Eigen::Vector3d origin() const { return origin_; }  // node (0, 0, 0)
  [[nodiscard]] Eigen::Vector3i dims() const { return dims_; }      // nodes per axis (>= 2 when not empty)
  [[nodiscard]] Eigen::Vector3d box_max() const;                    // the last node
  [[nodiscard]] const std::vector<std::uint16_t>& values() const { return values_; }  // for storage
  [[nodiscard]] double quantisation_step() const { return params_.max_distance / kLevels; }
  // Bound on |distance(p) - min(exact(p), max_distance)| inside the box: resolution * sqrt(3) / 2
  // (interpolation of a 1-Lipschitz function) + half a quantisation step + rounding slack.
  [[nodiscard]] double max_error_inside() const;

  // Rebuilds from stored parts (database load); returns false (and leaves *this unchanged) if they
  // are inconsistent: non-positive resolution / max_distance, dims < 2, non-finite origin, or
  // values.size() != dims.prod().
  [[nodiscard]] bool assign(const DistanceFieldParams& params, const Eigen::Vector3d& origin,
                            const Eigen::Vector3i& dims, std::vector<std::uint16_t> values);

 private:
  [[nodiscard]] double interpolate(const Vec3& p) const;  // p inside the box

  DistanceFieldParams params_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint16_t> values_;  // round(min(d, max_distance) / max_distance * 65535), x fastest
};

inline double DistanceField::interpolate(const Vec3& p) const {
  const Eigen::Vector3d u = (p - origin_) / params_.resolution;
  int i[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    i[a] = std::clamp(static_cast<int>(std::floor(u[a])), 0, dims_[a] - 2);
    t[a] = std::clamp(u[a] - i[a], 0.0, 1.0);
  }
  const std::size_t nx = static_cast<std::size_t>(dims_.x());
  const std::size_t slice = nx * static_cast<std::size_t>(dims_.y());
  const std::uint16_t* v = values_.data() + static_cast<std::size_t>(i[0]) +
                           nx * static_cast<std::size_t>(i[1]) + slice * static_cast<std::size_t>(i[2]);
  auto lerp = [](double a, double b, double s) { return a + (b - a) * s; };
  const double c00 = lerp(v[0], v[1], t[0]);
  const double c10 = lerp(v[nx], v[nx + 1], t[0]);
  const double c01 = lerp(v[slice], v[slice + 1], t[0]);
  const double c11 = lerp(v[slice + nx], v[slice + nx + 1], t[0]);
  const double c = lerp(lerp(c00, c10, t[1]), lerp(c01, c11, t[1]), t[2]);
  return c * quantisation_step();
}

inline double DistanceField::distance(const Vec3& p) const {
  if (empty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d hi = box_max();
  const Eigen::Vector3d q = p.cwiseMax(origin_).cwiseMin(hi);
  const double b = interpolate(q);
  const double a_sq = (p - q).squaredNorm();
  if (a_sq == 0.0) return b;
  return std::sqrt(a_sq + b * b);  // lower bound outside the box (header comment)
}

inline Eigen::Vector3d DistanceField::box_max() const {
  return origin_ + params_.resolution * (dims_.array() - 1).cast<double>().matrix();
}

}  // namespace haptoscope::geometry
