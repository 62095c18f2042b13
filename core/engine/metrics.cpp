#include "core/engine/metrics.hpp"

#include <algorithm>
#include <optional>

namespace haptoscope::engine {

double pose_error(const geometry::Cloud& points, const geometry::Pose& T_true, const geometry::Pose& T_est) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const geometry::Vec3& p : points) sum += (T_true * p - T_est * p).norm();  // METHOD.md §11
  return sum / static_cast<double>(points.size());
}

double symmetric_pose_error(const geometry::Cloud& points, const geometry::KdTree& tree,
                            const geometry::Pose& T_true, const geometry::Pose& T_est) {
  if (points.empty()) return 0.0;
  const geometry::Pose T_true_est = T_true.inverse() * T_est;  // estimated object frame -> true object frame
  const std::size_t stride = (points.size() + kSymmetricErrorSamples - 1) / kSymmetricErrorSamples;
  double sum = 0.0;
  std::size_t n = 0;
  int hint = -1;
  for (std::size_t i = 0; i < points.size(); i += stride, ++n) {
    const geometry::Neighbour nb =
        hint >= 0 ? tree.nearest(T_true_est * points[i], hint) : tree.nearest(T_true_est * points[i]);
    hint = nb.index;
    sum += nb.distance;  // ADD-S: nearest object point at the true pose
  }
  return sum / static_cast<double>(n);
}

double position_error(const geometry::Pose& T_true, const geometry::Pose& T_est) {
  return (T_true.translation() - T_est.translation()).norm();  // Appendix A
}

double orientation_error(const geometry::Pose& T_true, const geometry::Pose& T_est) {
  return geometry::rotation_angle(T_true.linear().transpose() * T_est.linear());  // Appendix A
}

GroundTruthMetrics step_metrics(const std::vector<recognition::TrackedHypothesis>& ranked, int true_object,
                                const geometry::Cloud& true_points, const geometry::Pose& T_world_object_true,
                                const geometry::KdTree* true_tree) {
  GroundTruthMetrics m;
  m.true_object = true_object;
  if (true_object < 0) return m;
  for (std::size_t i = 0; i < ranked.size(); ++i)
    if (ranked[i].hypothesis.object == true_object) {
      m.true_rank = static_cast<int>(i);
      break;
    }
  m.correct = m.true_rank == 0;
  if (!m.correct) return m;
  const geometry::Pose& T_est = ranked.front().hypothesis.T_world_object;
  m.pose_error_m = std::min(pose_error(true_points, T_world_object_true, T_est), kPoseErrorBound);
  m.position_error_m = std::min(position_error(T_world_object_true, T_est), kPositionErrorBound);
  m.orientation_error_rad = std::min(orientation_error(T_world_object_true, T_est), kOrientationErrorBound);
  std::optional<geometry::KdTree> own_tree;
  if (true_tree == nullptr || true_tree->size() != true_points.size())
    true_tree = &own_tree.emplace(true_points);
  m.symmetric_pose_error_m =
      std::min(symmetric_pose_error(true_points, *true_tree, T_world_object_true, T_est), kPoseErrorBound);
  return m;
}

}  // namespace haptoscope::engine
