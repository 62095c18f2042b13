#pragma once
// Per-step EEF offsets of a static hypothesis (a project choice, not in the thesis; docs/accuracy.md
// "Session 8: underwater"). The end-effector error of METHOD.md §10 is drawn once per exploration
// step, a translation N(0, sigma_eef) per world axis: every contact point of one step is shifted by the
// same vector e_s. PC_cum is then the object's surface cut into per-step patches, each displaced by
// its own e_s (underwater 1 cm per axis: the patches lie 3.5-9.8 mm off the surface at the recorded
// poses, 1.1-1.3 mm at the true ones), and Eq 5.1 of a rigid pose cannot tell near shapes apart.
//
// Given a hypothesis (object, T_world_object), estimate_step_offsets() gives the maximum-a-posteriori
// offset o_s of each step's points under the error model: point-to-plane residuals against the object's
// fine normals plus the prior o_s ~ N(0, sigma_eef^2 I),
//   o_s = argmin  sum_{i in s} (n_i . (p_i + o - q_i))^2 / sigma_point^2 + |o|^2 / sigma_eef^2
//       = (sum n_i n_i^T / sigma_point^2 + I / sigma_eef^2)^-1 sum n_i n_i^T (q_i - p_i) / sigma_point^2,
// q_i the nearest fine point of p_i + o_s (object frame, pairs farther than max_correspondence dropped),
// n_i its normal (over at most max_points_per_step points of the step, evenly strided: three unknowns
// per step; the cost), iterated `iterations` times from o_s = 0 (the patch slides only along the surface
// normals it touches; the prior holds the directions a patch leaves free). The pose is kept: a common
// shift of every step is the pose's business (ICP), the prior keeps it out of the offsets.
//
// Deterministic (single-threaded, exact nearest neighbours); thread-safe (const inputs).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

struct StepOffsetParams {
  double sigma_eef = 0.01;                    // m: prior std dev of a step's offset per axis (> 0)
  double sigma_point = 0.003;                 // m: std dev of one point-to-plane residual (> 0)
  double max_correspondence_distance = 0.03;  // m: pairs farther than this are dropped
  int iterations = 2;                         // nearest-point passes
  int max_points_per_step = 12;               // a step's offset is fitted on at most this many of its points
                                              // (evenly strided in cloud order; 0: all)
};

// `point_group[i]` in [0, groups): the step (group) of contact point i (sizes must match; a point with a
// group outside the range keeps no offset). `object_normals[k]`: unit normal of object_tree.points()[k].
// Returns one world-frame offset per group (zero for a group without pairs); on a size mismatch or an
// empty tree, every offset is zero.
[[nodiscard]] std::vector<Eigen::Vector3d> estimate_step_offsets(
    std::span<const geometry::Vec3> contact_world, std::span<const int> point_group, int groups,
    const geometry::KdTree& object_tree, std::span<const Eigen::Vector3d> object_normals,
    const geometry::Pose& T_world_object, const StepOffsetParams& params);

// p_i + offsets[point_group[i]] (points whose group is outside `offsets` unchanged).
[[nodiscard]] geometry::Cloud apply_step_offsets(std::span<const geometry::Vec3> contact_world,
                                                 std::span<const int> point_group,
                                                 std::span<const Eigen::Vector3d> offsets);

// The steps of PC_cum's points as a static recogniser sees them step after step: the contact map appends
// the voxels a step creates (mapping::ContactMap: earlier indices stay valid), so the points beyond the
// previous step's count are the current step's. update() with a cloud smaller than before (another
// cloud) starts over with every point at `step`.
class PointSteps {
 public:
  void update(std::size_t cloud_size, int step);
  [[nodiscard]] const std::vector<int>& steps() const { return steps_; }  // per point, the step index
  // Per point: the index of its step among the distinct steps seen (0 .. groups() - 1), for
  // estimate_step_offsets.
  [[nodiscard]] const std::vector<int>& groups_of_points() const { return group_; }
  [[nodiscard]] int groups() const { return groups_; }

 private:
  std::vector<int> steps_, group_;
  int groups_ = 0;
};

}  // namespace haptoscope::recognition
