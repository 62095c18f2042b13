#pragma once
// Batch RANSAC triplet sampling (METHOD.md §4 step 1): three input points, pairwise farther than
// triplet_min_dist, drawn from the points allowed as triplet members.

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "core/common/rng.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

using Triplet = std::array<int, 3>;  // indices into the input cloud

// Uniform draws from `eligible` (indices into `cloud`) with bounded retries: up to `attempts` first
// points, each with up to `attempts` tries for the second and the third. nullopt when no triplet was
// found (fewer than 3 eligible points, or the eligible points span too little).
[[nodiscard]] std::optional<Triplet> sample_triplet(const geometry::Cloud& cloud,
                                                    std::span<const int> eligible, double min_dist, Rng& rng,
                                                    int attempts = 64);

// The eligible points grouped by the exploration step that measured them (StepMaps::acquired_step), for
// triplets whose three points share one step's EEF error (RecognitionParams::triplet_same_step).
class StepGroups {
 public:
  // `step_of` has one entry per point of the cloud; `eligible` indexes into it.
  StepGroups(std::span<const int> eligible, std::span<const int> step_of);
  // The eligible points measured at the same step as `point` (an eligible point), `point` included.
  [[nodiscard]] std::span<const int> members(int point) const;

 private:
  std::vector<int> group_of_;             // per cloud point: its group, -1 when not eligible
  std::vector<std::vector<int>> groups_;  // per group: its eligible points, ascending
};

// As sample_triplet, but the second and third points are drawn from the first's step only: uniform
// first point among `eligible`, then up to `attempts` tries each among its step's eligible points.
[[nodiscard]] std::optional<Triplet> sample_triplet_same_step(const geometry::Cloud& cloud,
                                                              std::span<const int> eligible,
                                                              const StepGroups& groups, double min_dist,
                                                              Rng& rng, int attempts = 64);

}  // namespace haptoscope::recognition
