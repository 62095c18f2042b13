#pragma once
// Batch RANSAC triplet sampling (METHOD.md §4 step 1): three input points, pairwise farther than
// triplet_min_dist, drawn from the points allowed as triplet members.

#include <array>
#include <optional>
#include <span>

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

}  // namespace haptoscope::recognition
