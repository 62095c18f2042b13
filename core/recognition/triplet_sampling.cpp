#include "core/recognition/triplet_sampling.hpp"

#include <algorithm>
#include <map>

namespace haptoscope::recognition {

std::optional<Triplet> sample_triplet(const geometry::Cloud& cloud, std::span<const int> eligible,
                                      double min_dist, Rng& rng, int attempts) {
  if (eligible.size() < 3) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, eligible.size() - 1);
  const double min_sq = min_dist * min_dist;
  const auto far = [&](int a, int b) { return (cloud[a] - cloud[b]).squaredNorm() > min_sq; };
  for (int first = 0; first < attempts; ++first) {
    const int i1 = eligible[pick(rng)];
    int i2 = -1;
    for (int t = 0; t < attempts && i2 < 0; ++t) {
      const int c = eligible[pick(rng)];
      if (far(i1, c)) i2 = c;
    }
    if (i2 < 0) continue;
    for (int t = 0; t < attempts; ++t) {
      const int c = eligible[pick(rng)];
      if (far(i1, c) && far(i2, c)) return Triplet{i1, i2, c};
    }
  }
  return std::nullopt;
}

StepGroups::StepGroups(std::span<const int> eligible, std::span<const int> step_of)
    : group_of_(step_of.size(), -1) {
  std::map<int, int> group_of_step;
  for (const int i : eligible) {
    const int step = step_of[static_cast<std::size_t>(i)];
    const auto [it, added] = group_of_step.try_emplace(step, static_cast<int>(groups_.size()));
    if (added) groups_.emplace_back();
    groups_[static_cast<std::size_t>(it->second)].push_back(i);
    group_of_[static_cast<std::size_t>(i)] = it->second;
  }
}

std::span<const int> StepGroups::members(int point) const {
  const int g = group_of_[static_cast<std::size_t>(point)];
  if (g < 0) return {};
  return groups_[static_cast<std::size_t>(g)];
}

std::optional<Triplet> sample_triplet_same_step(const geometry::Cloud& cloud, std::span<const int> eligible,
                                                const StepGroups& groups, double min_dist, Rng& rng,
                                                int attempts) {
  if (eligible.size() < 3) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, eligible.size() - 1);
  const double min_sq = min_dist * min_dist;
  const auto far = [&](int a, int b) { return (cloud[a] - cloud[b]).squaredNorm() > min_sq; };
  for (int first = 0; first < attempts; ++first) {
    const int i1 = eligible[pick(rng)];
    const std::span<const int> same = groups.members(i1);
    if (same.size() < 3) continue;
    std::uniform_int_distribution<std::size_t> pick_same(0, same.size() - 1);
    int i2 = -1;
    for (int t = 0; t < attempts && i2 < 0; ++t) {
      const int c = same[pick_same(rng)];
      if (far(i1, c)) i2 = c;
    }
    if (i2 < 0) continue;
    for (int t = 0; t < attempts; ++t) {
      const int c = same[pick_same(rng)];
      if (far(i1, c) && far(i2, c)) return Triplet{i1, i2, c};
    }
  }
  return std::nullopt;
}

}  // namespace haptoscope::recognition
