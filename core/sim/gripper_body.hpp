#pragma once
// Sample points of the gripper's rigid bodies (link boxes behind the pads, palm disc), used for the
// approach contact test, penetration checks and the swept free-space volume (§3.5).

#include <Eigen/Core>
#include <vector>

#include "core/sim/gripper.hpp"

namespace haptoscope::sim {

// Samples of one link's box in its link frame: x in [-L/2, L/2] (L = link length), y in [-w/2, w/2],
// z in [-thickness, 0] (behind the foam base). A regular grid with at most `spacing` between
// neighbours, including the box's faces; surface_only keeps the points on the box's faces.
[[nodiscard]] std::vector<Eigen::Vector3d> link_box_samples(const GripperGeometry& geometry, int link,
                                                            double spacing, bool surface_only);

// Samples of the palm disc (radius palm_radius, in the EEF plane z = 0) on a square grid.
[[nodiscard]] std::vector<Eigen::Vector3d> palm_samples(const GripperGeometry& geometry, double spacing);

}  // namespace haptoscope::sim
