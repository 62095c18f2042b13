#include "core/exploration/random_grasp.hpp"

#include <cmath>
#include <random>

namespace haptoscope::exploration {

GraspTarget random_grasp_target(const sim::SurfaceSampler& sampler, Rng& rng, double standoff) {
  const sim::SurfaceSample s = sampler.sample(rng);
  std::uniform_real_distribution<double> roll_dist(0.0, 2.0 * M_PI);
  const double roll = roll_dist(rng);
  GraspTarget g;
  g.surface_point = s.point;
  g.surface_normal = s.normal;
  const Eigen::Vector3d approach = -s.normal;
  g.T_world_eef_start = geometry::Pose::Identity();
  g.T_world_eef_start.linear() = geometry::frame_with_z_axis(approach) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  g.T_world_eef_start.translation() = s.point + standoff * s.normal;
  return g;
}

GraspTarget random_grasp_target(const sim::Mesh& object_world, Rng& rng, double standoff) {
  const sim::SurfaceSampler sampler(object_world);
  return random_grasp_target(sampler, rng, standoff);
}

}  // namespace haptoscope::exploration
