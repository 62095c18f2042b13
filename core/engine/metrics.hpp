#pragma once
// Ground-truth metrics of one step (METHOD.md §11, Appendix A): rank of the true object, pose error
// (mean distance of the object's fine points between the true and the estimated pose), position
// error (distance between origins) and orientation error (angle of R_true^T R_est).

#include <cstddef>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"
#include "core/recognition/recognizer.hpp"

namespace haptoscope::engine {

inline constexpr double kPoseErrorBound = 0.04;        // m: METHOD.md §11, 4 cm
inline constexpr double kPositionErrorBound = 0.04;    // m: Appendix A
inline constexpr double kOrientationErrorBound = 1.0;  // rad: Appendix A

struct GroundTruthMetrics {
  int true_object = -1;  // database index of the true object (-1: not in the database)
  int true_rank = -1;    // 0-based rank of the best hypothesis of the true object; -1: none
  bool correct = false;  // the top-1 hypothesis is the true object
  // Of the top-1 hypothesis, bounded (min(value, bound)); the bound itself when the object is wrong.
  double pose_error_m = kPoseErrorBound;
  double position_error_m = kPositionErrorBound;
  double orientation_error_rad = kOrientationErrorBound;
  // Symmetry-aware pose error (ADD-S) of the top-1 hypothesis, bounded like pose_error_m.
  double symmetric_pose_error_m = kPoseErrorBound;
};

// Mean over `points` (object frame) of |T_true p - T_est p| (METHOD.md §11, unbounded). 0 for none.
[[nodiscard]] double pose_error(const geometry::Cloud& points, const geometry::Pose& T_true,
                                const geometry::Pose& T_est);
// Symmetry-aware pose error (ADD-S; not in the thesis): mean over `points` (object frame) of the
// distance from T_est p to the nearest point of the object at the true pose, i.e. from
// T_true^-1 T_est p to the nearest point of `tree` (built over `points`). An object turned about an
// axis of symmetry scores ~0 where pose_error() gives centimetres; never above pose_error(). At most
// kSymmetricErrorSamples points, evenly strided, are averaged (unbounded; 0 for none).
inline constexpr std::size_t kSymmetricErrorSamples = 4096;
[[nodiscard]] double symmetric_pose_error(const geometry::Cloud& points, const geometry::KdTree& tree,
                                          const geometry::Pose& T_true, const geometry::Pose& T_est);
// |t_true - t_est| (Appendix A, unbounded).
[[nodiscard]] double position_error(const geometry::Pose& T_true, const geometry::Pose& T_est);
// arccos((trace(R_true^T R_est) - 1) / 2) in [0, pi] (Appendix A, unbounded).
[[nodiscard]] double orientation_error(const geometry::Pose& T_true, const geometry::Pose& T_est);

// Metrics of a ranked hypothesis list (best first) against the truth. `true_points` are the true
// object's fine points (object frame); true_object < 0 means the true object is not in the database.
// `true_tree`: a k-d tree over true_points for the symmetric error (nullptr: built here).
[[nodiscard]] GroundTruthMetrics step_metrics(const std::vector<recognition::TrackedHypothesis>& ranked,
                                              int true_object, const geometry::Cloud& true_points,
                                              const geometry::Pose& T_world_object_true,
                                              const geometry::KdTree* true_tree = nullptr);

}  // namespace haptoscope::engine
