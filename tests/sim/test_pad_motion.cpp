// Pressing a single pad onto an object (edge following's approach, §8.4-8.5) against the analytic
// stopping distance.

#include <gtest/gtest.h>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/pad_motion.hpp"

namespace haptoscope::sim {
namespace {

TEST(PadMotion, PressStopsWhenTheDeepestSenselReachesTheTarget) {
  const sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::hi_res, 0, "pad");
  const RayCaster cube(make_box(Eigen::Vector3d::Constant(0.1)));  // top face at z = 0.05
  // Pad facing down (its +z = world -z), foam base 5 cm above the top face.
  geometry::Pose start = geometry::Pose::Identity();
  start.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.0, 0.0, 0.10);
  const auto press = press_pad(layout, start, cube, 0.2, 0.6);
  ASSERT_TRUE(press.has_value());
  // Free distance 5 cm; the pad stops with the surface 40 % of the 4 mm foam above the base.
  EXPECT_NEAR(press->travel, 0.05 - 0.004 * 0.4, 1e-9);
  EXPECT_NEAR(press->T_world_pad.translation().z(), 0.05 + 0.0016, 1e-9);
  EXPECT_EQ(pad_contact_sensels(layout, press->T_world_pad, cube), 27 * 12);
}

TEST(PadMotion, PressMissesBesideTheObjectAndWhenTravelIsTooShort) {
  const sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::hi_res, 0, "pad");
  const RayCaster cube(make_box(Eigen::Vector3d::Constant(0.1)));
  geometry::Pose start = geometry::Pose::Identity();
  start.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.3, 0.0, 0.10);  // 30 cm to the side
  EXPECT_FALSE(press_pad(layout, start, cube, 0.2, 0.6).has_value());
  start.translation() = Eigen::Vector3d(0.0, 0.0, 0.10);
  EXPECT_FALSE(press_pad(layout, start, cube, 0.02, 0.6).has_value());  // 2 cm + 4 mm foam < 5 cm
  EXPECT_FALSE(press_pad(layout, start, cube, 0.2, 0.0).has_value());   // no target
}

TEST(PadMotion, HalfOverTheEdgeHalfTheSenselsTouch) {
  const sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::hi_res, 0, "pad");
  const RayCaster cube(make_box(Eigen::Vector3d::Constant(0.1)));
  geometry::Pose start = geometry::Pose::Identity();
  start.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // The pad centre over the cube's y = -0.05 edge, its 12 columns (pad y = world -y, 2.5 mm pitch)
  // across it: the 6 columns with world y > -0.05 touch, the other 6 hang over the edge.
  start.translation() = Eigen::Vector3d(0.0, -0.05, 0.10);
  const auto press = press_pad(layout, start, cube, 0.2, 0.6);
  ASSERT_TRUE(press.has_value());
  EXPECT_EQ(pad_contact_sensels(layout, press->T_world_pad, cube), 27 * 6);
}

}  // namespace
}  // namespace haptoscope::sim
