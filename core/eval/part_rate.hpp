#pragma once
// The part recognition rate's per-step ground truth (METHOD.md §11: "% runs with a correct part in
// the top 5 part matches"; issue 6 "Experiments"), as a pure function of one step's region matches.
//
// Definition (project decision, docs/parts.md "Evaluation"): at step t a run has a **correct part**
// when some alive region has, among its first `top_k` (5) part matches (the region filter's state,
// best first), a match that
//   (1) names a part of the true object, and
//   (2) places it where it truly is: the symmetric pose error (ADD-S: the mean, over the part's dense
//       points at the match's pose, of the distance to its dense cloud at the true pose
//       T_world_object_true * T_object_part) is <= `pose_tolerance` (1 cm).
// Without (2) a part of the right object at any pose would count (`id_correct`, reported beside it
// as an upper bound: the definition of docs/parts.md's first measurement). ADD-S, not ADD, because
// the parts are symmetric (a cylinder's rim, a prism's outline): a part turned about its own axis of
// symmetry lies on the same surface. Which region carries the match does not matter (§11 counts runs).

#include <functional>
#include <string>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::eval {

inline constexpr int kPartTopK = 5;                  // METHOD.md §11
inline constexpr double kPartPoseTolerance = 0.01;   // m, ADD-S of the part (project decision)
inline constexpr double kPartPoseErrorBound = 0.04;  // m, as the object's pose error (§11)

// One part match of a region, by the part's identity (object name, part index within the object).
struct PartMatchRef {
  std::string object;
  int part_index = 0;
  geometry::Pose T_world_part = geometry::Pose::Identity();
};

// The true object's parts: index within the object and T_object_part.
struct TruePart {
  int part_index = 0;
  geometry::Pose T_object_part = geometry::Pose::Identity();
};

// ADD-S (m, unbounded) of the true object's part `part_index` between a matched pose and its true pose.
using PartPoseErrorFn = std::function<double(int part_index, const geometry::Pose& T_world_part_matched,
                                             const geometry::Pose& T_world_part_true)>;

struct PartStepMetrics {
  bool correct = false;     // a correct part (1 and 2 above) in some alive region's top k
  bool id_correct = false;  // a part of the true object in some alive region's top k, any pose
  int rank = -1;            // 0-based best rank of a correct match over the regions; -1: none
  // The smallest ADD-S of a true-object part match in some region's top k, bounded at
  // kPartPoseErrorBound; the bound when no region names a part of the true object.
  double pose_error_m = kPartPoseErrorBound;
  bool operator==(const PartStepMetrics&) const = default;
};

// `regions`: each alive region's matches, best first (any length: only the first top_k count).
[[nodiscard]] PartStepMetrics part_step_metrics(const std::vector<std::vector<PartMatchRef>>& regions,
                                                const std::string& true_object,
                                                const geometry::Pose& T_world_object_true,
                                                const std::vector<TruePart>& true_parts,
                                                const PartPoseErrorFn& pose_error, int top_k = kPartTopK,
                                                double pose_tolerance = kPartPoseTolerance);

}  // namespace haptoscope::eval
