#include "core/database/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/rng.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::database {

std::vector<sim::SurfaceSample> coverage_surface_samples(const sim::Mesh& mesh, int count,
                                                         std::uint64_t seed) {
  Rng rng(seed);
  return sample_surface(mesh, static_cast<std::size_t>(std::max(count, 0)), rng);
}

geometry::Cloud coverage_samples(const sim::Mesh& mesh, int count, std::uint64_t seed) {
  geometry::Cloud out;
  for (const sim::SurfaceSample& s : coverage_surface_samples(mesh, count, seed)) out.push_back(s.point);
  return out;
}

std::vector<std::uint8_t> covered_samples(const geometry::Cloud& samples, const geometry::KdTree& cloud_tree,
                                          double distance) {
  std::vector<std::uint8_t> out(samples.size(), 0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const geometry::Neighbour n = cloud_tree.nearest(samples[i]);
    out[i] = n.index >= 0 && n.distance <= distance ? 1 : 0;
  }
  return out;
}

double coverage_share(const geometry::Cloud& samples, const geometry::KdTree& cloud_tree, double distance) {
  if (samples.empty()) return 0.0;
  std::size_t covered = 0;
  for (std::uint8_t c : covered_samples(samples, cloud_tree, distance)) covered += c;
  return static_cast<double>(covered) / static_cast<double>(samples.size());
}

CoverageTracker::CoverageTracker(geometry::Cloud samples, double distance)
    : samples_(std::move(samples)),
      distance_(distance),
      covered_(samples_.size(), 0),
      eligible_count_(samples_.size()) {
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
      if (eligible_.empty() || eligible_[k] != 0) ++eligible_covered_;
    }
  });
  return share();
}

void CoverageTracker::set_eligible(std::vector<std::uint8_t> eligible) {
  eligible_ = std::move(eligible);
  eligible_.resize(samples_.size(), 0);
  eligible_count_ = eligible_covered_ = 0;
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    eligible_count_ += eligible_[k] != 0 ? 1 : 0;
    eligible_covered_ += eligible_[k] != 0 && covered_[k] != 0 ? 1 : 0;
  }
}

void CoverageTracker::set_covered(const std::vector<std::uint8_t>& covered) {
  covered_count_ = eligible_covered_ = 0;
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    covered_[k] = k < covered.size() && covered[k] != 0 ? 1 : 0;
    covered_count_ += covered_[k];
    eligible_covered_ += covered_[k] != 0 && (eligible_.empty() || eligible_[k] != 0) ? 1 : 0;
  }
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
    if (stamp_[k] != stamp_value_ && (eligible_.empty() || eligible_[k] != 0)) {
      stamp_[k] = stamp_value_;
      ++fresh;
    }
  });
  return eligible_count_ == 0 ? 0.0 : static_cast<double>(fresh) / static_cast<double>(eligible_count_);
}

std::optional<std::size_t> CoverageTracker::random_uncovered(Rng& rng) const {
  const std::size_t left = eligible_count_ - eligible_covered_;
  if (left == 0) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, left - 1);
  std::size_t k = pick(rng);
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (covered_[i] == 0 && (eligible_.empty() || eligible_[i] != 0) && k-- == 0) return i;
  return std::nullopt;
}

double CoverageTracker::share() const {
  return samples_.empty() ? 0.0 : static_cast<double>(covered_count_) / static_cast<double>(samples_.size());
}

double CoverageTracker::eligible_share() const {
  return eligible_count_ == 0 ? 0.0
                              : static_cast<double>(eligible_covered_) / static_cast<double>(eligible_count_);
}

}  // namespace haptoscope::database
