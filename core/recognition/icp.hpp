#pragma once
// Lean point-to-point ICP of a contact cloud (world frame) onto an object's fine cloud (KdTree, object
// frame), starting from a hypothesis pose, with the total pose change limited (METHOD.md §6, thesis
// §5.3.1: "by putting a limit on the maximum allowed change in pose with ICP, we ensure that the new
// hypothesis still remains in the vicinity of the original hypothesis").
//
// Each iteration: every source point is taken into the object frame by the current pose and paired
// with its exact nearest object point (seeded with the previous iteration's answer); pairs farther
// than max_correspondence_distance are dropped; Arun's SVD (arun.hpp) gives the update.
//
// The limit: with D = T_initial^-1 T_current (the change in the object frame), the translation of D
// (= |t_current - t_initial|, the displacement of the object origin) is scaled down to at most
// max_translation and the rotation angle of D to at most max_rotation (same axis), after every
// iteration. The two measures do not depend on where the world origin is. The next iteration starts
// from the clamped pose, so a pose pinned at the limit stops moving and converges there (limited).
//
// Termination: after max_iterations, or as soon as an iteration moved no source point by more than
// `convergence` against the object (max_point_motion() of the iteration's pose change, a bound from
// the source cloud's centroid and radius). A physical length instead of a tiny pose change: the
// contact points are measured to about a millimetre (sigma_sensel 0.8 mm, fine cloud leaf 2 mm), so a
// tenth of a millimetre (the default) is below anything the evaluation can tell apart. The thesis
// gives no ICP stopping rule; this is a project choice (docs/performance.md).

#include <span>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

struct RecognitionParams;

struct IcpParams {
  int max_iterations = 20;
  double max_correspondence_distance = 0.03;  // m
  double max_translation = 0.02;              // m: limit on |t_result - t_initial|
  double max_rotation = 0.2;                  // rad: limit on angle(R_initial^T R_result)
  double convergence = 1e-4;                  // m: stop when an iteration moves no source point farther
  bool final_statistics = true;  // false: skip the pass that measures rmse / correspondences at the result
};
// The methods' ICP parameters (final_statistics off: they use the pose and the correction only).
[[nodiscard]] IcpParams icp_params(const RecognitionParams& params);

struct IcpResult {
  geometry::Pose T_world_object = geometry::Pose::Identity();  // the refined hypothesis pose
  geometry::Pose correction =
      geometry::Pose::Identity();  // world frame: T_world_object = correction * initial
  int iterations = 0;              // iterations that updated the pose
  bool converged = false;          // the last iteration moved no source point farther than `convergence`
  bool limited = false;            // the returned pose sits on the max_translation / max_rotation limit
  double rmse = 0.0;               // m, over the correspondences at the returned pose (final_statistics)
  int correspondences = 0;         // pairs within max_correspondence_distance there (final_statistics)
};

// Upper bound of max_i |W p_i - p_i| over points p_i within `radius` of `centre`, for a rigid motion W:
// |W centre - centre| + 2 sin(theta / 2) radius (theta = rotation angle of W). ICP's stopping rule,
// with W = T_before T_after^-1 (a source point's object-frame motion, seen in the world frame).
[[nodiscard]] double max_point_motion(const geometry::Pose& W, const geometry::Vec3& centre, double radius);

// The source cloud's centroid and the radius about it that contains every point: the sphere
// max_point_motion() bounds a pose change's point motion over (the ICP stopping rules).
struct SourceSphere {
  geometry::Vec3 centre = geometry::Vec3::Zero();
  double radius = 0.0;
};
[[nodiscard]] SourceSphere source_sphere(std::span<const geometry::Vec3> source_world);

// Per-iteration diagnostics of one align_icp call (bench/recognition_step.cpp --icp-stats).
struct IcpIterationTrace {
  double step_translation = 0.0;  // m: translation of T_before^-1 T_after of the iteration
  double step_rotation = 0.0;     // rad: rotation angle of the same
  int queries = 0;                // nearest-point queries of the iteration
  int pairs = 0;                  // of which within max_correspondence_distance
  bool limited = false;           // the pose was clamped by the limit
  bool same_nearest = false;      // every query's nearest point is the previous iteration's
  double max_point_motion = 0.0;  // m: max_point_motion() of the iteration (the stopping rule's figure)
  int within[4] = {0, 0, 0, 0};   // pairs with nearest distance <= 2, 5, 10, 20 mm
};

// The limit on its own: scales the translation of D = T_initial^-1 T (object frame) down to at most
// max_translation and its rotation angle to at most max_rotation (same axis); true if it had to.
bool clamp_pose_change(geometry::Pose& D, const IcpParams& params);

// Fewer than 3 correspondences or a degenerate fit stops the iterations (converged = false) and keeps
// the pose reached so far. Deterministic: single-threaded, exact nearest neighbours.
[[nodiscard]] IcpResult align_icp(std::span<const geometry::Vec3> source_world,
                                  const geometry::KdTree& object_tree,
                                  const geometry::Pose& T_world_object_initial, const IcpParams& params,
                                  std::vector<IcpIterationTrace>* trace = nullptr);

}  // namespace haptoscope::recognition
