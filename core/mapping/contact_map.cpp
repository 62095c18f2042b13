#include "core/mapping/contact_map.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::mapping {

std::size_t ContactMap::KeyHash::operator()(const Eigen::Vector3i& k) const noexcept {
  const auto u = [](int v) { return static_cast<std::size_t>(static_cast<std::uint32_t>(v)); };
  return (u(k.x()) * 73856093U) ^ (u(k.y()) * 19349663U) ^ (u(k.z()) * 83492791U);
}

ContactMap::ContactMap(double leaf) : leaf_(leaf) {}

int ContactMap::add(const geometry::Cloud& points, int step) {
  int created = 0;
  for (const geometry::Vec3& p : points) {
    if (!p.allFinite()) continue;
    ++raw_points_;
    if (leaf_ <= 0.0) {  // no filtering (as geometry::voxel_grid_filter)
      cloud_.push_back(p);
      step_.push_back(step);
      ++created;
      continue;
    }
    // Eq 3.3 fusion: append, then voxel-grid filter (same cube keys as geometry::voxel_grid_filter).
    const Eigen::Vector3i key(static_cast<int>(std::floor(p.x() / leaf_)),
                              static_cast<int>(std::floor(p.y() / leaf_)),
                              static_cast<int>(std::floor(p.z() / leaf_)));
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(cloud_.size()));
    if (inserted) {
      cloud_.push_back(p);
      step_.push_back(step);
      sum_.push_back(p);
      count_.push_back(1);
      ++created;
      continue;
    }
    const auto i = static_cast<std::size_t>(it->second);
    sum_[i] += p;
    ++count_[i];
    cloud_[i] = sum_[i] / count_[i];
    // Steps arrive in order, so the first step stays the earliest; min() keeps it so for any order.
    step_[i] = std::min(step_[i], step);
  }
  return created;
}

}  // namespace haptoscope::mapping
