// Random grasp targets: on the surface, approach along minus the normal from the standoff, random roll.

#include <gtest/gtest.h>

#include <cmath>

#include "core/exploration/random_grasp.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::exploration {
namespace {

TEST(RandomGrasp, StartsStandoffAwayAlongNormalFacingTheSurface) {
  const geometry::Pose T_world_object = geometry::pose_from_xyz_rpy(0.5, -0.2, 0.3, 0.1, 0.2, 0.3);
  const sim::Mesh box = sim::transformed(sim::make_box(Eigen::Vector3d(0.1, 0.06, 0.04)), T_world_object);
  Rng rng(3);
  double roll_spread = 0.0;
  Eigen::Vector3d first_x = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200; ++i) {
    const GraspTarget g = random_grasp_target(box, rng, 0.15);
    // The surface point lies on the box: inside the slab of one face.
    const Eigen::Vector3d local = T_world_object.inverse() * g.surface_point;
    EXPECT_LE(local.cwiseAbs().maxCoeff(), 0.05 + 1e-12);
    const Eigen::Vector3d margin = (Eigen::Vector3d(0.05, 0.03, 0.02) - local.cwiseAbs());
    EXPECT_LT(margin.minCoeff(), 1e-12);  // on at least one face
    const Eigen::Matrix3d R = g.T_world_eef_start.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((R.col(2) + g.surface_normal).norm(), 1e-12);
    EXPECT_LT((g.T_world_eef_start.translation() - (g.surface_point + 0.15 * g.surface_normal)).norm(),
              1e-12);
    // Outward normal: stepping along it leaves the box.
    const Eigen::Vector3d out = T_world_object.inverse() * (g.surface_point + 0.01 * g.surface_normal);
    EXPECT_GT((out.cwiseAbs() - Eigen::Vector3d(0.05, 0.03, 0.02)).maxCoeff(), 0.0);
    if (i == 0) first_x = R.col(0);
    roll_spread = std::max(roll_spread, (R.col(0) - first_x).norm());
  }
  EXPECT_GT(roll_spread, 1.0);  // the roll about z varies
}

TEST(RandomGrasp, SameSeedSameTarget) {
  const sim::Mesh s = sim::make_icosphere(0.05, 2);
  Rng a(11), b(11);
  const GraspTarget ga = random_grasp_target(s, a, 0.1);
  const GraspTarget gb = random_grasp_target(s, b, 0.1);
  EXPECT_EQ(ga.surface_point, gb.surface_point);
  EXPECT_TRUE(ga.T_world_eef_start.isApprox(gb.T_world_eef_start, 0.0));
}

}  // namespace
}  // namespace haptoscope::exploration
