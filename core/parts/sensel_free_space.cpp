#include "core/parts/sensel_free_space.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::parts {
namespace {

constexpr int kBits = 21;  // per axis: +-2^20 leaves (+-2 km at 2 mm)
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);
constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;

std::uint64_t key_of(const Eigen::Vector3d& p, double leaf) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::int64_t>(std::floor(p[a] / leaf)) + kOffset;
    key = (key << kBits) | (static_cast<std::uint64_t>(i) & kMask);
  }
  return key;
}

geometry::Vec3 centre_of(std::uint64_t key, double leaf) {
  geometry::Vec3 p;
  for (int a = 2; a >= 0; --a) {
    const auto i = static_cast<std::int64_t>(key & kMask) - kOffset;
    p[a] = (static_cast<double>(i) + 0.5) * leaf;
    key >>= kBits;
  }
  return p;
}

}  // namespace

void SenselFreeSpace::add(const session::FreeSpace& free_space, const geometry::Cloud& step_contacts) {
  if (params_.spacing <= 0.0 || params_.leaf <= 0.0) return;
  const geometry::KdTree own(step_contacts);
  const std::size_t rays = std::min(free_space.ray_origins.size(), free_space.ray_ends.size());
  std::vector<std::uint64_t> added;
  for (std::size_t i = 0; i < rays; ++i) {
    const Eigen::Vector3d o = free_space.ray_origins[i].cast<double>();
    const Eigen::Vector3d e = free_space.ray_ends[i].cast<double>();
    if (!o.allFinite() || !e.allFinite()) continue;
    const double length = (e - o).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / params_.spacing)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = o + (e - o) * (static_cast<double>(k) / n);
      if (!step_contacts.empty() && own.nearest(p).distance <= params_.own_clearance) continue;
      added.push_back(key_of(p, params_.leaf));
    }
  }
  std::sort(added.begin(), added.end());
  added.erase(std::unique(added.begin(), added.end()), added.end());
  std::vector<std::uint64_t> merged;
  merged.reserve(keys_.size() + added.size());
  std::set_union(keys_.begin(), keys_.end(), added.begin(), added.end(), std::back_inserter(merged));
  keys_ = std::move(merged);
}

geometry::Cloud SenselFreeSpace::cloud(const geometry::Cloud& contact_cloud) const {
  geometry::Cloud out;
  out.reserve(keys_.size());
  const geometry::KdTree tree(contact_cloud);
  for (std::uint64_t key : keys_) {
    const geometry::Vec3 p = centre_of(key, params_.leaf);
    if (!contact_cloud.empty() && tree.nearest(p).distance <= params_.contact_clearance) continue;
    out.push_back(p);
  }
  return out;
}

}  // namespace haptoscope::parts
