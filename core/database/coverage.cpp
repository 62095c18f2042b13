#include "core/database/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/rng.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::database {

geometry::Cloud coverage_samples(const sim::Mesh& mesh, int count, std::uint64_t seed) {
  Rng rng(seed);
  geometry::Cloud out;
  for (const sim::SurfaceSample& s : sample_surface(mesh, static_cast<std::size_t>(std::max(count, 0)), rng))
    out.push_back(s.point);
  return out;
}

double coverage_share(const geometry::Cloud& samples, const geometry::KdTree& cloud_tree, double distance) {
  if (samples.empty()) return 0.0;
  std::size_t covered = 0;
  for (const auto& s : samples) {
    const geometry::Neighbour n = cloud_tree.nearest(s);
    if (n.index >= 0 && n.distance <= distance) ++covered;
  }
  return static_cast<double>(covered) / static_cast<double>(samples.size());
}

CoverageTracker::CoverageTracker(geometry::Cloud samples, double distance)
    : samples_(std::move(samples)), distance_(distance), covered_(samples_.size(), 0) {
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Eigen::Vector3d c = (samples_[i] / distance_).array().floor();
    cells_[key(static_cast<long long>(c.x()), static_cast<long long>(c.y()), static_cast<long long>(c.z()))]
        .push_back(static_cast<int>(i));
  }
}

std::uint64_t CoverageTracker::key(long long x, long long y, long long z) const {
  constexpr long long kOffset = 1LL << 20;
  constexpr std::uint64_t kMask = (1ULL << 21) - 1;
  return ((static_cast<std::uint64_t>(x + kOffset) & kMask) << 42) |
         ((static_cast<std::uint64_t>(y + kOffset) & kMask) << 21) |
         (static_cast<std::uint64_t>(z + kOffset) & kMask);
}

template <class F>
void CoverageTracker::for_each_uncovered_near(const geometry::Cloud& points, F&& f) const {
  const double d2 = distance_ * distance_;
  for (const auto& p : points) {
    const Eigen::Vector3d c = (p / distance_).array().floor();
    const auto cx = static_cast<long long>(c.x()), cy = static_cast<long long>(c.y()),
               cz = static_cast<long long>(c.z());
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const auto k = static_cast<std::size_t>(i);
            if (covered_[k] == 0 && (samples_[k] - p).squaredNorm() <= d2) f(k);
          }
        }
  }
}

double CoverageTracker::add(const geometry::Cloud& points) {
  for_each_uncovered_near(points, [&](std::size_t k) {
    if (covered_[k] == 0) {
      covered_[k] = 1;
      ++covered_count_;
    }
  });
  return share();
}

double CoverageTracker::gain(const geometry::Cloud& points) const {
  if (samples_.empty()) return 0.0;
  if (stamp_.size() != samples_.size()) stamp_.assign(samples_.size(), 0);
  if (++stamp_value_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  std::size_t fresh = 0;
  for_each_uncovered_near(points, [&](std::size_t k) {
    if (stamp_[k] != stamp_value_) {
      stamp_[k] = stamp_value_;
      ++fresh;
    }
  });
  return static_cast<double>(fresh) / static_cast<double>(samples_.size());
}

std::optional<Eigen::Vector3d> CoverageTracker::random_uncovered(Rng& rng) const {
  const std::size_t left = samples_.size() - covered_count_;
  if (left == 0) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, left - 1);
  std::size_t k = pick(rng);
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (covered_[i] == 0 && k-- == 0) return samples_[i];
  return std::nullopt;
}

double CoverageTracker::share() const {
  return samples_.empty() ? 0.0 : static_cast<double>(covered_count_) / static_cast<double>(samples_.size());
}

}  // namespace haptoscope::database
