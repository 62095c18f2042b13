#include "core/eval/part_rate.hpp"

#include <algorithm>

namespace haptoscope::eval {

PartStepMetrics part_step_metrics(const std::vector<std::vector<PartMatchRef>>& regions,
                                  const std::string& true_object, const geometry::Pose& T_world_object_true,
                                  const std::vector<TruePart>& true_parts, const PartPoseErrorFn& pose_error,
                                  int top_k, double pose_tolerance) {
  PartStepMetrics out;
  for (const std::vector<PartMatchRef>& matches : regions) {
    const int n = std::min<int>(top_k, static_cast<int>(matches.size()));
    for (int rank = 0; rank < n; ++rank) {
      const PartMatchRef& m = matches[static_cast<std::size_t>(rank)];
      if (m.object != true_object) continue;
      const auto part = std::find_if(true_parts.begin(), true_parts.end(),
                                     [&](const TruePart& p) { return p.part_index == m.part_index; });
      if (part == true_parts.end()) continue;  // not a part of the true object's part set
      out.id_correct = true;
      const double error =
          pose_error(m.part_index, m.T_world_part, T_world_object_true * part->T_object_part);
      out.pose_error_m = std::min(out.pose_error_m, std::min(error, kPartPoseErrorBound));
      if (error <= pose_tolerance) {
        out.correct = true;
        out.rank = out.rank < 0 ? rank : std::min(out.rank, rank);
      }
    }
  }
  return out;
}

}  // namespace haptoscope::eval
