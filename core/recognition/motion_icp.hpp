#pragma once
// The movable method's motion estimate (METHOD.md §7, thesis §5.5.2 "Motion Estimation"): ICP of the
// step's new contact points PC_new onto a hypothesis' object from its last pose gives the object's
// motion dT. The thesis uses ICP (point-to-point, as align_icp() in icp.hpp); one step's patches
// constrain a motion poorly (a patch on a face lets the pose slide along it, a rotation about an axis of
// symmetry is free, and every point of a step shares the 2 mm EEF error), so the estimate drifts.
//
// **Project choice** (not in the thesis; docs/accuracy.md "Session 6: movable"): align_motion_icp() is a
// maximum-a-posteriori ICP of the motion: point-to-plane residuals against the object's fine normals
// (Huber-weighted at 2 sigma_point) plus the motion model of §6.4 / METHOD.md §10 as a Gaussian prior,
// translation N(0, sigma_t) per axis and rotation N(0, sigma_r) per axis about the object's origin
// (the recorder's motion), both relative to the start pose. Gauss-Newton in the object frame; the
// directions the patches leave free stay where the prior puts them (no motion) instead of where the
// point-to-point pairs drag them. The same total pose-change limit as align_icp() (clamp_pose_change).
//
// Each iteration: source points into the object frame by the current pose; exact nearest fine point
// (pairs farther than max_correspondence_distance dropped); residual n . (s - q) with the model normal
// n at q; one damped Gauss-Newton update of (rotation, translation) with the prior; clamp; stop when no
// source point moved farther than `convergence` (max_point_motion(), as align_icp()).

#include <span>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"
#include "core/recognition/icp.hpp"

namespace haptoscope::recognition {

struct MotionIcpParams {
  int max_iterations = 20;
  double max_correspondence_distance = 0.03;  // m
  double max_translation = 0.09;              // m: limit on |t_result - t_initial| (as IcpParams)
  double max_rotation = 0.78;                 // rad: limit on angle(R_initial^T R_result)
  double convergence = 1e-4;                  // m: stop when an iteration moves no source point farther
  double sigma_t = 0.01;                      // m: prior std dev of the translation per axis
  double sigma_r = 0.087;                     // rad: prior std dev of the rotation per axis
  double sigma_point = 0.003;                 // m: std dev of one point-to-plane residual
};

// `object_normals[i]` is the unit normal of object_tree.points()[i] (the database's fine normals; the
// sign does not matter). Fewer than 3 pairs stops the iterations and keeps the pose reached so far.
// Deterministic (single-threaded, exact nearest neighbours). rmse / correspondences are not filled.
[[nodiscard]] IcpResult align_motion_icp(std::span<const geometry::Vec3> source_world,
                                         const geometry::KdTree& object_tree,
                                         std::span<const Eigen::Vector3d> object_normals,
                                         const geometry::Pose& T_world_object_initial,
                                         const MotionIcpParams& params);

}  // namespace haptoscope::recognition
