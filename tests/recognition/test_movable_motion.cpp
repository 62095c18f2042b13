// The movable method's motion-estimate parameters (movable_motion.hpp), shared by bricpsf_movable.cpp
// and bench_movable_diagnose: the limits follow the maximum motion, the MAP prior is a third of it.

#include <gtest/gtest.h>

#include <numbers>

#include "core/recognition/movable_motion.hpp"

namespace haptoscope::recognition {
namespace {

TEST(MovableMotion, IcpLimitsAreThreeTimesTheMaximumMotion) {
  RecognitionParams p;
  p.max_motion = 0.02;
  p.max_motion_rotation = 0.3;
  p.icp_max_iterations_movable = 17;
  p.icp_max_correspondence = 0.01;  // below max_motion: pairs are accepted up to the maximum motion
  const IcpParams icp = movable_icp_params(p);
  EXPECT_EQ(icp.max_iterations, 17);
  EXPECT_DOUBLE_EQ(icp.max_translation, 0.06);
  EXPECT_DOUBLE_EQ(icp.max_rotation, 0.9);
  EXPECT_DOUBLE_EQ(icp.max_correspondence_distance, 0.02);
  EXPECT_DOUBLE_EQ(icp.convergence, p.icp_convergence);
  p.icp_max_correspondence = 0.05;  // above it: kept
  EXPECT_DOUBLE_EQ(movable_icp_params(p).max_correspondence_distance, 0.05);
  // Another factor (the bench's --icp-factor); the rotation limit stops at pi.
  EXPECT_DOUBLE_EQ(movable_icp_params(p, 1.0).max_translation, 0.02);
  EXPECT_DOUBLE_EQ(movable_icp_params(p, 20.0).max_rotation, std::numbers::pi);
}

TEST(MovableMotion, MapPriorIsAThirdOfTheMaximumMotionWithTheIcpLimits) {
  RecognitionParams p;
  p.max_motion = 0.03;
  p.max_motion_rotation = 0.26;
  p.sigma_point_movable = 0.004;
  IcpParams icp = movable_icp_params(p);
  icp.max_iterations = 9;
  const MotionIcpParams m = motion_icp_params(p, icp);
  EXPECT_EQ(m.max_iterations, 9);
  EXPECT_DOUBLE_EQ(m.max_translation, icp.max_translation);
  EXPECT_DOUBLE_EQ(m.max_rotation, icp.max_rotation);
  EXPECT_DOUBLE_EQ(m.max_correspondence_distance, icp.max_correspondence_distance);
  EXPECT_DOUBLE_EQ(m.convergence, icp.convergence);
  EXPECT_DOUBLE_EQ(m.sigma_t, 0.01);
  EXPECT_NEAR(m.sigma_r, 0.26 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.sigma_point, 0.004);
}

}  // namespace
}  // namespace haptoscope::recognition
