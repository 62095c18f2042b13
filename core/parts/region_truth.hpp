#pragma once
// Ground truth of a region for the experiments (docs/parts.md "Accuracy"): which part of the true
// object the region's input cloud lies on, and where that part is among the region filter's matches.
// The true part is the part of the true object, placed at the ground-truth pose, with the most
// region points within `distance` of its dense cloud. A match "is" the true part when it names that
// part; its pose error is the symmetric mean distance (ADD-S over the part's dense points) between
// the part at the match's pose and at the true pose, so a part's symmetry does not count as error.

#include <vector>

#include "core/parts/part_database.hpp"
#include "core/parts/part_fitting.hpp"

namespace haptoscope::parts {

struct RegionTruth {
  int part = -1;              // index into PartDatabase; -1: no point of the region is on the true object
  double share = 0.0;         // share of the region's points within `distance` of the true part
  double object_share = 0.0;  // share within `distance` of any part of the true object
  int rank = -1;              // 0-based position of the first match naming the true part; -1: none
  double pose_error_m = 0.0;  // ADD-S of that match (0 when rank < 0)
};

[[nodiscard]] RegionTruth region_truth(const geometry::Cloud& region_points,
                                       const std::vector<PartMatch>& matches, const PartDatabase& parts,
                                       int true_object, const geometry::Pose& T_world_object,
                                       double distance = 0.005);

// ADD-S of a part between two of its poses: the mean, over its dense points at T_a, of the distance
// to its dense cloud at T_b (distance field; points are taken every `stride`).
[[nodiscard]] double part_pose_error(const PartDatabase& parts, int part, const geometry::Pose& T_a,
                                     const geometry::Pose& T_b, int stride = 4);

}  // namespace haptoscope::parts
