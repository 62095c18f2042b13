#pragma once
// Geometric probes of the simulated object used by the pad simulation and the grasp behaviours:
// inside tests, foam-contact heights along a pad normal, and a bounding-box quick reject.

#include <Eigen/Core>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_types.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::sim {

struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1.0);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1.0);  // empty by default

  // True when the ball of radius r around c may touch the box.
  [[nodiscard]] bool touches_ball(const Eigen::Vector3d& c, double r) const;
};

[[nodiscard]] Bounds mesh_bounds(const Mesh& mesh);

// True when p lies inside the (closed, outward-wound) object: the first hit of a ray along a fixed
// skew direction, or along its opposite, is a back face. Either ray suffices, which makes the test
// conservative (p counts as inside) on open meshes and meshes with holes.
[[nodiscard]] bool inside_object(const RayCaster& object, const Eigen::Vector3d& p);

// Height above the foam base at which the object's surface meets the ray base + h * normal, in
// [0, z_max]: 0 when the base is inside the object (backward check along -normal, or a back face
// first along +normal), z_max when the surface is not within the foam.
[[nodiscard]] double surface_height(const RayCaster& object, const Eigen::Vector3d& base,
                                    const Eigen::Vector3d& normal, double z_max);

// Noiseless compressions 1 - h / z_max of every sensel; all zero without a ray when the pad (with its
// foam) cannot reach the object's bounding box.
[[nodiscard]] std::vector<double> pad_compressions_within(const sensor::SensorLayout& layout,
                                                          const geometry::Pose& T_world_pad,
                                                          const RayCaster& object, const Bounds& bounds);

// Radius of a ball around the pad origin that contains the pad's foam.
[[nodiscard]] double pad_reach(const sensor::SensorLayout& layout);

}  // namespace haptoscope::sim
