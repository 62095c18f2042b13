// Gripper forward kinematics: pad ids and names, orthonormal frames, inward-facing pads, coupling.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/sim/gripper.hpp"

namespace haptoscope::sim {
namespace {

bool orthonormal_right_handed(const geometry::Pose& T) {
  return (T.linear().transpose() * T.linear()).isApprox(Eigen::Matrix3d::Identity(), 1e-12) &&
         std::abs(T.linear().determinant() - 1.0) < 1e-12;
}

TEST(GripperKinematics, SixPadsWithIdsNamesAndFingerLinks) {
  const Gripper gripper(sensor::PadKind::standard);
  const std::vector<std::string> names = {"finger0_proximal", "finger0_distal",   "finger1_proximal",
                                          "finger1_distal",   "finger2_proximal", "finger2_distal"};
  ASSERT_EQ(gripper.pads().size(), 6u);
  for (int id = 0; id < 6; ++id) {
    const sensor::SensorLayout& pad = gripper.pads()[static_cast<std::size_t>(id)];
    EXPECT_EQ(pad.id, id);
    EXPECT_EQ(pad.name, names[static_cast<std::size_t>(id)]);
    EXPECT_EQ(pad.finger, id / 2);
    EXPECT_EQ(pad.link, id % 2);
    EXPECT_EQ(pad.rows, 12);
  }
  EXPECT_EQ(Gripper(sensor::PadKind::hi_res).pads()[0].rows, 27);
}

TEST(GripperKinematics, PadFramesAreOrthonormalForManyStates) {
  const Gripper gripper(sensor::PadKind::standard);
  for (double b : {-1.0, 0.0, 0.5, 1.05}) {
    for (double q1 : {-0.35, 0.0, 0.7, 1.5}) {
      for (double q2 : {0.0, 0.6, 1.4}) {
        GripperState s;
        s.base_rotation = b;
        s.proximal = {q1, q1, q1};
        s.distal = {q2, q2, q2};
        for (int id = 0; id < 6; ++id) {
          EXPECT_TRUE(orthonormal_right_handed(gripper.T_eef_pad(id, s))) << id;
          EXPECT_TRUE(gripper.T_eef_pad(id, s).isApprox(gripper.T_eef_link(id / 2, id % 2, s)));
        }
      }
    }
  }
}

TEST(GripperKinematics, OpenGripperPadsFaceTheGraspInterior) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState open;
  for (int id = 0; id < 6; ++id) {
    const geometry::Pose T = gripper.T_eef_pad(id, open);
    const Eigen::Vector3d n = T.linear().col(2);
    Eigen::Vector3d to_axis = -T.translation();
    to_axis.z() = 0.0;
    // Inward, tilted outwards by exactly the open angle (distal joints are straight when open).
    const double tilt = std::cos(open.proximal[static_cast<std::size_t>(id / 2)] +
                                 open.distal[static_cast<std::size_t>(id / 2)]);
    EXPECT_NEAR(n.dot(to_axis.normalized()), tilt, 1e-9) << "pad " << id;
    EXPECT_GT(T.translation().z(), 0.0) << "pad " << id;  // in front of the palm
    // Pad x runs along the link towards the fingertip (away from the palm when open).
    EXPECT_NEAR(T.linear().col(0).z(), tilt, 1e-9) << "pad " << id;
  }
  // Distal pads sit beyond the proximal pads.
  for (int f = 0; f < 3; ++f)
    EXPECT_GT(gripper.T_eef_pad(2 * f + 1, open).translation().z(),
              gripper.T_eef_pad(2 * f, open).translation().z());
}

TEST(GripperKinematics, LinkGeometryMatchesTheParameters) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperGeometry& g = gripper.geometry();
  GripperState s;
  s.proximal = {0.0, 0.0, 0.0};
  // Straight fingers: proximal pad centre at half the link length above the palm circle.
  for (int f = 0; f < 3; ++f) {
    const Eigen::Vector3d p = gripper.T_eef_pad(2 * f, s).translation();
    EXPECT_NEAR(p.head<2>().norm(), g.palm_radius, 1e-12);
    EXPECT_NEAR(p.z(), 0.5 * g.proximal_length, 1e-12);
    const Eigen::Vector3d d = gripper.T_eef_pad(2 * f + 1, s).translation();
    EXPECT_NEAR(d.z(), g.proximal_length + 0.5 * g.distal_length, 1e-12);
  }
  // Middle finger opposite the coupled pair: at -x.
  EXPECT_NEAR(gripper.T_eef_pad(4, s).translation().x(), -g.palm_radius, 1e-12);
  EXPECT_NEAR(gripper.T_eef_pad(0, s).translation().y(), -gripper.T_eef_pad(2, s).translation().y(), 1e-12);
}

TEST(GripperKinematics, FlexionClosesTowardsThePalmAxis) {
  const Gripper gripper(sensor::PadKind::standard);
  GripperState a;
  a.proximal = {0.0, 0.0, 0.0};
  GripperState b = a;
  b.proximal = {0.2, 0.2, 0.2};
  GripperState c = b;
  c.distal = {0.3, 0.3, 0.3};
  for (int f = 0; f < 3; ++f) {
    const double ra = gripper.T_eef_pad(2 * f + 1, a).translation().head<2>().norm();
    const double rb = gripper.T_eef_pad(2 * f + 1, b).translation().head<2>().norm();
    const double rc = gripper.T_eef_pad(2 * f + 1, c).translation().head<2>().norm();
    EXPECT_LT(rb, ra);
    EXPECT_LT(rc, rb);
    // The distal joint stays where the proximal link ends when only the distal joint moves.
    const geometry::Pose Tb = gripper.T_eef_pad(2 * f, b);
    const Eigen::Vector3d joint = Tb * Eigen::Vector3d(0.5 * gripper.geometry().proximal_length, 0, 0);
    const geometry::Pose Tc = gripper.T_eef_pad(2 * f + 1, c);
    const Eigen::Vector3d joint_c = Tc * Eigen::Vector3d(-0.5 * gripper.geometry().distal_length, 0, 0);
    EXPECT_LT((joint - joint_c).norm(), 1e-12);
  }
}

TEST(GripperKinematics, CoupledBaseRotationTurnsFingers0And1TowardsTheMiddleFinger) {
  const Gripper gripper(sensor::PadKind::standard);
  GripperState s;
  s.proximal = {0.0, 0.0, 0.0};
  s.base_rotation = std::numbers::pi / 3.0;
  const Eigen::Vector3d n0 = gripper.T_eef_pad(0, s).linear().col(2);
  const Eigen::Vector3d n1 = gripper.T_eef_pad(2, s).linear().col(2);
  const Eigen::Vector3d n2 = gripper.T_eef_pad(4, s).linear().col(2);
  EXPECT_LT((n0 - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((n1 - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((n2 - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);  // the middle finger does not rotate
  // Base positions do not move with the rotation.
  GripperState s0 = s;
  s0.base_rotation = 0.0;
  EXPECT_LT((gripper.T_eef_pad(0, s).translation() - gripper.T_eef_pad(0, s0).translation()).norm(), 1e-12);

  const std::vector<double> j0 = gripper.finger_joint_angles(0, s);
  const std::vector<double> j1 = gripper.finger_joint_angles(1, s);
  const std::vector<double> j2 = gripper.finger_joint_angles(2, s);
  ASSERT_EQ(j0.size(), 3u);
  EXPECT_DOUBLE_EQ(j0[0], -s.base_rotation);
  EXPECT_DOUBLE_EQ(j1[0], s.base_rotation);
  EXPECT_DOUBLE_EQ(j2[0], 0.0);
  EXPECT_DOUBLE_EQ(j2[1], s.proximal[2]);
  EXPECT_DOUBLE_EQ(j2[2], s.distal[2]);
}

}  // namespace
}  // namespace haptoscope::sim
