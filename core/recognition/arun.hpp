#pragma once
// Least-squares rigid transform from point correspondences by SVD (Arun, Huang & Blostein 1987), with
// the reflection fix (Umeyama 1991): the R in SO(3) and t minimising sum |target_i - (R source_i + t)|^2.
// Used by Batch RANSAC triplet registration (§4.3 step 3) and every ICP iteration.

#include <span>

#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

enum class RigidFitStatus {
  ok,
  size_mismatch,   // source.size() != target.size()
  too_few_points,  // fewer than 3 correspondences
  degenerate,      // collinear or coincident points: the rotation about their line is undetermined
};

struct RigidFit {
  geometry::Pose T_target_source = geometry::Pose::Identity();  // identity unless status == ok
  RigidFitStatus status = RigidFitStatus::ok;
  double rmse = 0.0;  // of the fitted correspondences (m)
  [[nodiscard]] bool ok() const { return status == RigidFitStatus::ok; }
};

// `degenerate_tol`: the fit is degenerate when the second singular value of the cross-covariance is
// <= degenerate_tol times the first (collinear points give exactly 0; coplanar points are fine).
[[nodiscard]] RigidFit fit_rigid_transform(std::span<const geometry::Vec3> source,
                                           std::span<const geometry::Vec3> target,
                                           double degenerate_tol = 1e-9);

[[nodiscard]] const char* to_string(RigidFitStatus status);

}  // namespace haptoscope::recognition
