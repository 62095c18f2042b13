#include "core/parts/exit_strategy.hpp"

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::parts {

double part_overlap(const geometry::Cloud& part_points, const geometry::Pose& T_world_part,
                    const geometry::Cloud& region_points, double overlap_distance) {
  if (part_points.empty() || region_points.empty()) return 0.0;
  const geometry::KdTree tree(region_points);
  std::size_t overlapped = 0;
  for (const auto& p : part_points)
    if (tree.nearest(T_world_part * p).distance <= overlap_distance) ++overlapped;
  return static_cast<double>(overlapped) / static_cast<double>(part_points.size());  // n_overlap / N
}

ExitDecision exit_decision(const geometry::Cloud& part_points, const geometry::Pose& T_world_part,
                           double quality, const geometry::Cloud& region_points, const ExitParams& params) {
  ExitDecision d;
  d.overlap = part_overlap(part_points, T_world_part, region_points, params.overlap_distance);
  d.quality = quality;
  d.recognised = d.overlap > params.overlap_min && d.quality > params.part_quality_min;
  return d;
}

}  // namespace haptoscope::parts
