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

#include <span>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

struct RecognitionParams;

struct IcpParams {
  int max_iterations = 20;
  double max_correspondence_distance = 0.03;  // m
  double max_translation = 0.02;              // m: limit on |t_result - t_initial|
  double max_rotation = 0.2;                  // rad: limit on angle(R_initial^T R_result)
  double convergence = 1e-6;                  // m and rad: stop when an iteration moves less than this
};
[[nodiscard]] IcpParams icp_params(const RecognitionParams& params);

struct IcpResult {
  geometry::Pose T_world_object = geometry::Pose::Identity();  // the refined hypothesis pose
  geometry::Pose correction =
      geometry::Pose::Identity();  // world frame: T_world_object = correction * initial
  int iterations = 0;              // iterations that updated the pose
  bool converged = false;          // the last iteration moved less than `convergence`
  bool limited = false;            // the returned pose sits on the max_translation / max_rotation limit
  double rmse = 0.0;               // m, over the correspondences at the returned pose
  int correspondences = 0;         // pairs within max_correspondence_distance at the returned pose
};

// The limit on its own: scales the translation of D = T_initial^-1 T (object frame) down to at most
// max_translation and its rotation angle to at most max_rotation (same axis); true if it had to.
bool clamp_pose_change(geometry::Pose& D, const IcpParams& params);

// Fewer than 3 correspondences or a degenerate fit stops the iterations (converged = false) and keeps
// the pose reached so far. Deterministic: single-threaded, exact nearest neighbours.
[[nodiscard]] IcpResult align_icp(std::span<const geometry::Vec3> source_world,
                                  const geometry::KdTree& object_tree,
                                  const geometry::Pose& T_world_object_initial, const IcpParams& params);

}  // namespace haptoscope::recognition
