#include "core/features/tactile_feature_fusion.hpp"

#include <stdexcept>
#include <string>
#include <unordered_map>

namespace haptoscope::features {

void running_mean_update(Fpfh& f, int counter, const Fpfh& observed) {
  const float c = static_cast<float>(counter);
  for (int b = 0; b < kFpfhSize; ++b) f[b] = (c * f[b] + observed[b]) / (c + 1.0f);  // Eq 9.1
}

std::vector<std::uint8_t> image_border(const std::vector<int>& sensels, int rows, int cols) {
  std::vector<std::uint8_t> out(sensels.size(), 1);
  if (rows <= 0 || cols <= 0) return out;
  for (std::size_t i = 0; i < sensels.size(); ++i) {
    const int r = sensels[i] / cols, c = sensels[i] % cols;
    out[i] = r <= 0 || c <= 0 || r >= rows - 1 || c >= cols - 1 ? 1 : 0;
  }
  return out;
}

std::vector<Fpfh> image_features(const geometry::Cloud& points, const std::vector<Eigen::Vector3d>& normals,
                                 double feature_radius) {
  if (normals.size() != points.size())
    throw std::invalid_argument("image_features: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  return compute_fpfh(points, normals, feature_radius);  // the image's own points only (§9.1.2)
}

std::vector<Eigen::Vector3d> image_normals(const geometry::Cloud& points,
                                           const std::vector<Eigen::Vector3d>& pad_normals,
                                           double normal_radius) {
  if (pad_normals.size() != points.size())
    throw std::invalid_argument("image_normals: " + std::to_string(pad_normals.size()) + " pad normals for " +
                                std::to_string(points.size()) + " points");
  if (normal_radius <= 0.0) return pad_normals;
  std::vector<Eigen::Vector3d> n = estimate_normals(points, normal_radius);
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!(n[i].squaredNorm() > 0.0))
      n[i] = pad_normals[i];
    else if (n[i].dot(pad_normals[i]) < 0.0)
      n[i] = -n[i];
  }
  return n;
}

void TactileFeatureFusion::resize(std::size_t points) {
  if (points <= features_.size()) return;
  Fpfh zero;
  zero.fill(0.0f);
  features_.resize(points, zero);
  counters_.resize(points, 0);
}

void TactileFeatureFusion::add_image(const std::vector<int>& cloud_index, const std::vector<Fpfh>& features,
                                     const std::vector<std::uint8_t>& border) {
  if (features.size() != cloud_index.size() || border.size() != cloud_index.size())
    throw std::invalid_argument("TactileFeatureFusion::add_image: " + std::to_string(features.size()) +
                                " features and " + std::to_string(border.size()) + " border flags for " +
                                std::to_string(cloud_index.size()) + " points");
  for (int i : cloud_index)
    if (i >= static_cast<int>(features_.size()))
      throw std::invalid_argument("TactileFeatureFusion::add_image: point index " + std::to_string(i) +
                                  " past the " + std::to_string(features_.size()) + " cumulative points");
  // This image's observation of each cumulative point: the mean of its interior sensels there.
  struct Observation {
    Fpfh sum{};
    int n = 0;
  };
  std::unordered_map<int, Observation> seen;
  std::vector<int> order;  // first-seen order, so the result does not depend on hashing
  for (std::size_t k = 0; k < cloud_index.size(); ++k) {
    if (cloud_index[k] < 0 || border[k] != 0) continue;  // border sensels update nothing (§9.1.2)
    auto [it, inserted] = seen.try_emplace(cloud_index[k]);
    if (inserted) order.push_back(cloud_index[k]);
    for (int b = 0; b < kFpfhSize; ++b) it->second.sum[b] += features[k][b];
    ++it->second.n;
  }
  for (int i : order) {
    const Observation& o = seen.at(i);
    Fpfh mean;
    for (int b = 0; b < kFpfhSize; ++b) mean[b] = o.sum[b] / static_cast<float>(o.n);
    const auto u = static_cast<std::size_t>(i);
    running_mean_update(features_[u], counters_[u], mean);  // Eq 9.1
    ++counters_[u];
  }
}

}  // namespace haptoscope::features
