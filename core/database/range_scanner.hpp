#pragma once
// The simulated laser scanner (thesis §4.2): a pinhole range camera that returns the first surface
// hit of each pixel ray, in the object frame.

#include <Eigen/Core>

#include "core/geometry/pose.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::database {

struct ScannerView {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // scanner centre (object frame, m)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();    // the optical axis passes through this point
  double half_fov = 0.25;                              // rad, half the opening of the square image
  int rays_per_side = 64;
  Eigen::Vector2d jitter = Eigen::Vector2d::Zero();  // sub-pixel offset in [-0.5, 0.5)^2
};

// First hits of rays_per_side^2 rays, row by row (deterministic order). Missed rays give nothing.
[[nodiscard]] geometry::Cloud range_scan(const sim::RayCaster& caster, const ScannerView& view);

// Half field of view that covers a sphere of `radius` seen from `distance` (pi/2 when inside it).
[[nodiscard]] double covering_half_fov(double radius, double distance);

}  // namespace haptoscope::database
