#include "core/database/scan_merge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace haptoscope::database {

MergedCloud voxel_merge(const geometry::Cloud& points, const geometry::Cloud& viewpoints, double leaf) {
  MergedCloud out;
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, std::size_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.allFinite()) continue;
    keyed.push_back({Key{static_cast<std::int64_t>(std::floor(p.x() / leaf)),
                         static_cast<std::int64_t>(std::floor(p.y() / leaf)),
                         static_cast<std::int64_t>(std::floor(p.z() / leaf))},
                     i});
  }
  std::sort(keyed.begin(), keyed.end());  // by key, then by input index: deterministic sums
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), view = Eigen::Vector3d::Zero();
    while (b < keyed.size() && keyed[b].first == keyed[a].first) {
      const std::size_t i = keyed[b].second;
      sum += points[i];
      if (i < viewpoints.size()) {
        const Eigen::Vector3d d = viewpoints[i] - points[i];
        if (d.norm() > 0.0) view += d.normalized();
      }
      ++b;
    }
    out.points.push_back(sum / static_cast<double>(b - a));
    out.view_dirs.push_back(view.norm() > 0.0 ? Eigen::Vector3d(view.normalized()) : Eigen::Vector3d::Zero());
    a = b;
  }
  return out;
}

geometry::Cloud viewpoints_of(const MergedCloud& cloud) {
  geometry::Cloud v(cloud.points.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = cloud.points[i] + 0.1 * cloud.view_dirs[i];
  return v;
}

}  // namespace haptoscope::database
