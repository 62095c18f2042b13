#pragma once
// Tactile-Image features (thesis §9.1, METHOD.md §3): the FPFH of each Tactile Image's contact points
// is computed from that image's points only, then fused into the cumulative cloud: a new point within
// `leaf` of an existing point updates that point's feature by the running mean of Eq 9.1,
// f_new = (counter f_old + f') / (counter + 1); other new points are appended with their feature.
// Points of sensels on the image border update nothing (§9.1.1: the border looks like an edge).

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::features {

// One Tactile Image's contribution: its contact points (world), their FPFH from these points only,
// and which of them may update the cumulative features (false: a border sensel).
struct TactileImageFeatures {
  geometry::Cloud points;
  std::vector<Fpfh> features;
  std::vector<bool> use;
};

// The FPFH of one image's points (normals flipped towards `sensor_position`, the pad's position at
// recording time), use = !on_border per point.
[[nodiscard]] TactileImageFeatures tactile_image_features(const geometry::Cloud& points,
                                                          const std::vector<bool>& on_border,
                                                          const Eigen::Vector3d& sensor_position,
                                                          const FeatureParams& params);

class TactileFeatureCloud {
 public:
  explicit TactileFeatureCloud(double leaf = 0.005);

  // Fuses one image (Eq 9.1). Sizes of points / features / use must match (throws
  // std::invalid_argument otherwise). Returns the number of points appended.
  std::size_t add(const TactileImageFeatures& image);

  [[nodiscard]] const geometry::Cloud& points() const { return points_; }
  [[nodiscard]] const std::vector<Fpfh>& features() const { return features_; }
  [[nodiscard]] const std::vector<int>& counters() const { return counters_; }  // images fused per point
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] double leaf() const { return leaf_; }

  // Index of the point nearest to p within `leaf`, or -1.
  [[nodiscard]] int find_near(const Eigen::Vector3d& p) const;

 private:
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const noexcept;
  };
  [[nodiscard]] Eigen::Vector3i key(const Eigen::Vector3d& p) const;
  double leaf_;
  geometry::Cloud points_;
  std::vector<Fpfh> features_;
  std::vector<int> counters_;
  std::unordered_map<Eigen::Vector3i, std::vector<int>, KeyHash> grid_;
};

}  // namespace haptoscope::features
