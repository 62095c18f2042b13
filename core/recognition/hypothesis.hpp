#pragma once
// A recognition hypothesis (METHOD.md §4 step 5, §6): an object of the database, its pose and its
// evaluation (Eq 5.1 weight with its factors). Plain data: BRICPSF assigns stable ids, tracks the origin
// and keeps the per-step history elsewhere.

#include <cstdint>

#include "core/geometry/pose.hpp"
#include "core/recognition/evaluation.hpp"

namespace haptoscope::recognition {

enum class HypothesisOrigin : std::uint8_t {
  ransac,   // sampled by Batch RANSAC at step origin_step
  evolved,  // carried over and refined by BRICPSF (ICP)
  part_fitting,  // an object hypothesis of recognition by parts (part fitting, thesis §9.3.4)
};

struct Hypothesis {
  std::int64_t id = -1;  // stable id; Batch RANSAC sets the generation index triplet * R + sample
  int object = -1;       // index into database::Database::objects
  geometry::Pose T_world_object = geometry::Pose::Identity();  // maps object frame to world
  Evaluation evaluation;                                       // weight, wt_cont, wt_free, ...
  HypothesisOrigin origin = HypothesisOrigin::ransac;
  int origin_step = -1;  // exploration step that created it (-1: not set)
  int triplet = -1;      // Batch RANSAC provenance: the input triplet ...
  int sample = -1;       // ... and the registration sample within it

  [[nodiscard]] double weight() const { return evaluation.weight; }
};

// Ranking order, best first: higher log_weight (ln Eq 5.1, stays finite where the weight underflows),
// then the lower object index, then the lower id. A strict weak order, so sorting is deterministic.
[[nodiscard]] inline bool ranks_before(const Hypothesis& a, const Hypothesis& b) {
  if (a.evaluation.log_weight != b.evaluation.log_weight)
    return a.evaluation.log_weight > b.evaluation.log_weight;
  if (a.object != b.object) return a.object < b.object;
  return a.id < b.id;
}

[[nodiscard]] inline const char* to_string(HypothesisOrigin origin) {
  return origin == HypothesisOrigin::ransac    ? "ransac"
         : origin == HypothesisOrigin::evolved ? "evolved"
                                               : "part-fitting";
}

}  // namespace haptoscope::recognition
