#include "core/mapping/contact_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace haptoscope::mapping {

std::size_t ContactMap::KeyHash::operator()(const Eigen::Vector3i& k) const noexcept {
  const auto u = [](int v) { return static_cast<std::size_t>(static_cast<std::uint32_t>(v)); };
  return (u(k.x()) * 73856093U) ^ (u(k.y()) * 19349663U) ^ (u(k.z()) * 83492791U);
}

ContactMap::ContactMap(double leaf) : leaf_(leaf) {}

int ContactMap::add(const geometry::Cloud& points, int step) {
  const std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
  const std::vector<std::uint8_t> border(points.size(), 1);
  return add(points, step, normals, border);
}

std::vector<Eigen::Vector3d> ContactMap::normals() const {
  std::vector<Eigen::Vector3d> out(normal_sum_.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double norm = normal_sum_[i].norm();
    if (norm > 1e-12) out[i] = normal_sum_[i] / norm;
  }
  return out;
}

int ContactMap::add(const geometry::Cloud& points, int step, const std::vector<Eigen::Vector3d>& normals,
                    const std::vector<std::uint8_t>& border, std::vector<int>* point_index) {
  if (normals.size() != points.size() || border.size() != points.size())
    throw std::invalid_argument("ContactMap::add: " + std::to_string(normals.size()) + " normals and " +
                                std::to_string(border.size()) + " border flags for " +
                                std::to_string(points.size()) + " points");
  int created = 0;
  if (point_index != nullptr) point_index->assign(points.size(), -1);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const geometry::Vec3& p = points[k];
    if (!p.allFinite()) continue;
    if (point_index != nullptr) (*point_index)[k] = static_cast<int>(cloud_.size());  // if it is new
    const geometry::Vec3 n = normals[k].allFinite() ? normals[k] : geometry::Vec3::Zero();
    const std::uint8_t b = border[k] != 0 ? 1 : 0;
    ++raw_points_;
    if (leaf_ <= 0.0) {  // no filtering (as geometry::voxel_grid_filter)
      cloud_.push_back(p);
      step_.push_back(step);
      normal_sum_.push_back(n);
      boundary_.push_back(b);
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
      normal_sum_.push_back(n);
      boundary_.push_back(b);
      ++created;
      continue;
    }
    const auto i = static_cast<std::size_t>(it->second);
    if (point_index != nullptr) (*point_index)[k] = it->second;
    sum_[i] += p;
    ++count_[i];
    cloud_[i] = sum_[i] / count_[i];
    normal_sum_[i] += n;
    boundary_[i] = static_cast<std::uint8_t>(boundary_[i] & b);
    // Steps arrive in order, so the first step stays the earliest; min() keeps it so for any order.
    step_[i] = std::min(step_[i], step);
  }
  return created;
}

}  // namespace haptoscope::mapping
