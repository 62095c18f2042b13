#pragma once
// Widest Unexplored Cone (§3.6, METHOD.md §8): the next exploration direction is the axis of the
// widest cone with its vertex at the centroid of PC_cum that contains no contact point.

#include <Eigen/Core>

#include "core/geometry/pose.hpp"

namespace haptoscope::exploration {

struct Cone {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  double half_angle = 0.0;                          // rad, in [0, pi]
};

struct WucParams {
  int candidates = 2000;       // Fibonacci-sphere directions of the global scan
  int refined = 8;             // best candidates refined by a local pattern search
  double min_step = 1e-5;      // rad: the refinement stops below this step
  double min_distance = 1e-9;  // m: points closer than this to the vertex carry no direction
};

// The unit direction maximising the minimum angle to all point directions (seen from `vertex`), and
// that angle. Deterministic. No usable point (empty cloud, all points at the vertex): axis +z,
// half_angle pi. A single direction: the opposite direction, half_angle pi.
[[nodiscard]] Cone widest_unexplored_cone(const geometry::Cloud& points, const Eigen::Vector3d& vertex,
                                          const WucParams& params = {});

// The minimum angle between `axis` and the point directions (pi when there are none): the half
// angle of the empty cone around `axis`. Reference for tests.
[[nodiscard]] double empty_cone_half_angle(const geometry::Cloud& points, const Eigen::Vector3d& vertex,
                                           const Eigen::Vector3d& axis, double min_distance = 1e-9);

struct WristTarget {
  Eigen::Vector3d position;    // where the cone axis meets the bounding sphere (radius 2 s_objmax)
  Eigen::Vector3d approach;    // unit, = -axis: the wrist then moves straight back towards the object
  geometry::Pose T_world_eef;  // EEF frame at `position` with z = approach (x chosen deterministically)
};

[[nodiscard]] WristTarget wuc_wrist_target(const Cone& cone, const Eigen::Vector3d& vertex, double s_objmax);

}  // namespace haptoscope::exploration
