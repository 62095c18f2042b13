#pragma once
// Ground-truth metrics of one step (METHOD.md §11, Appendix A): rank of the true object, pose error
// (mean distance of the object's fine points between the true and the estimated pose), position
// error (distance between origins) and orientation error (angle of R_true^T R_est).

#include <vector>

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
};

// Mean over `points` (object frame) of |T_true p - T_est p| (METHOD.md §11, unbounded). 0 for none.
[[nodiscard]] double pose_error(const geometry::Cloud& points, const geometry::Pose& T_true,
                                const geometry::Pose& T_est);
// |t_true - t_est| (Appendix A, unbounded).
[[nodiscard]] double position_error(const geometry::Pose& T_true, const geometry::Pose& T_est);
// arccos((trace(R_true^T R_est) - 1) / 2) in [0, pi] (Appendix A, unbounded).
[[nodiscard]] double orientation_error(const geometry::Pose& T_true, const geometry::Pose& T_est);

// Metrics of a ranked hypothesis list (best first) against the truth. `true_points` are the true
// object's fine points (object frame); true_object < 0 means the true object is not in the database.
[[nodiscard]] GroundTruthMetrics step_metrics(const std::vector<recognition::TrackedHypothesis>& ranked,
                                              int true_object, const geometry::Cloud& true_points,
                                              const geometry::Pose& T_world_object_true);

}  // namespace haptoscope::engine
