#pragma once
// Random grasps (§6.1.1, the hardware experiments): approach a random, area-weighted surface point
// along minus its normal, with a random roll about the approach axis.

#include <Eigen/Core>

#include "core/common/rng.hpp"
#include "core/geometry/pose.hpp"
#include "core/sim/mesh.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::exploration {

struct GraspTarget {
  geometry::Pose T_world_eef_start;  // EEF z = approach direction (= -surface normal), `standoff` away
  Eigen::Vector3d surface_point;     // world
  Eigen::Vector3d surface_normal;    // world, outward
};

// `object_world`: the object mesh in world coordinates (sim::transformed(mesh, T_world_object)).
// Builds a SurfaceSampler per call; use the overload below to draw many targets from one mesh.
[[nodiscard]] GraspTarget random_grasp_target(const sim::Mesh& object_world, Rng& rng, double standoff);
[[nodiscard]] GraspTarget random_grasp_target(const sim::SurfaceSampler& object_world, Rng& rng,
                                              double standoff);

}  // namespace haptoscope::exploration
