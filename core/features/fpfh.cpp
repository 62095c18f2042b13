#include "core/features/fpfh.hpp"

#include <cmath>

namespace haptoscope::features {

std::vector<Fpfh> compute_fpfh(const geometry::Cloud& points, const FeatureParams& params,
                               const geometry::Cloud& viewpoints, const std::vector<int>& query_indices) {
  const std::vector<Eigen::Vector3d> normals =
      estimate_normals(points, params.normal_radius, viewpoints, params.threads);
  return compute_fpfh(points, normals, params.feature_radius, query_indices, params.threads);
}

double feature_distance(const Fpfh& a, const Fpfh& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace haptoscope::features
