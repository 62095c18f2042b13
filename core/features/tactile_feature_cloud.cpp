#include "core/features/tactile_feature_cloud.hpp"

#include <cmath>
#include <stdexcept>

#include "core/features/tactile_feature_fusion.hpp"

namespace haptoscope::features {

TactileImageFeatures tactile_image_features(const geometry::Cloud& points, const std::vector<bool>& on_border,
                                            const Eigen::Vector3d& sensor_position,
                                            const FeatureParams& params) {
  if (on_border.size() != points.size())
    throw std::invalid_argument("tactile_image_features: one border flag per point expected");
  TactileImageFeatures out;
  out.points = points;
  out.features = compute_fpfh(points, params, geometry::Cloud{sensor_position});
  out.use.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out.use[i] = !on_border[i];
  return out;
}

std::size_t TactileFeatureCloud::KeyHash::operator()(const Eigen::Vector3i& k) const noexcept {
  return static_cast<std::size_t>(k.x()) * 73856093u ^ static_cast<std::size_t>(k.y()) * 19349663u ^
         static_cast<std::size_t>(k.z()) * 83492791u;
}

TactileFeatureCloud::TactileFeatureCloud(double leaf) : leaf_(leaf) {}

Eigen::Vector3i TactileFeatureCloud::key(const Eigen::Vector3d& p) const {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / leaf_)),
                         static_cast<int>(std::floor(p.y() / leaf_)),
                         static_cast<int>(std::floor(p.z() / leaf_)));
}

int TactileFeatureCloud::find_near(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i k = key(p);
  int best = -1;
  double best_d = leaf_;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = grid_.find(k + Eigen::Vector3i(dx, dy, dz));
        if (it == grid_.end()) continue;
        for (int i : it->second) {
          const double d = (points_[static_cast<std::size_t>(i)] - p).norm();
          if (d < best_d || (d == best_d && best >= 0 && i < best)) {
            best_d = d;
            best = i;
          }
        }
      }
  return best;
}

std::size_t TactileFeatureCloud::add(const TactileImageFeatures& image) {
  if (image.features.size() != image.points.size() || image.use.size() != image.points.size())
    throw std::invalid_argument("TactileFeatureCloud::add: points, features and use differ in size");
  std::size_t appended = 0;
  for (std::size_t i = 0; i < image.points.size(); ++i) {
    if (!image.use[i] || !image.points[i].allFinite()) continue;  // border sensels update nothing (§9.1.2)
    const int near = find_near(image.points[i]);
    if (near >= 0) {
      const std::size_t n = static_cast<std::size_t>(near);
      running_mean_update(features_[n], counters_[n], image.features[i]);  // Eq 9.1
      counters_[n] += 1;
      continue;
    }
    grid_[key(image.points[i])].push_back(static_cast<int>(points_.size()));
    points_.push_back(image.points[i]);
    features_.push_back(image.features[i]);
    counters_.push_back(1);
    ++appended;
  }
  return appended;
}

}  // namespace haptoscope::features
