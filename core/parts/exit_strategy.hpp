#pragma once
// The exit strategy for object-part recognition (thesis §9.3.3): a region is recognised when the top
// part match covers enough of its part, n_overlap / N > overlap_min (n_overlap: points of the matched
// part's dense cloud, transformed by the match's T_world_part, with an input region point within
// overlap_distance; N: the part's dense point count), AND the match's Eq 5.1 weight exceeds
// part_quality_min. Then the explorer stops exploring the region; otherwise it explores it further.

#include "core/geometry/pose.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::parts {

struct ExitDecision {
  double overlap = 0.0;  // n_overlap / N
  double quality = 0.0;  // Eq 5.1 weight of the top match
  bool recognised = false;
};

// n_overlap / N of `part_points` (part frame) placed by T_world_part against `region_points` (world).
[[nodiscard]] double part_overlap(const geometry::Cloud& part_points, const geometry::Pose& T_world_part,
                                  const geometry::Cloud& region_points, double overlap_distance);

[[nodiscard]] ExitDecision exit_decision(const geometry::Cloud& part_points,
                                         const geometry::Pose& T_world_part, double quality,
                                         const geometry::Cloud& region_points, const ExitParams& params);

}  // namespace haptoscope::parts
