// Pressing the sensing pad onto the surface (sim/pad_press.hpp): a flat face gives a full patch, a
// sphere a disc of the analytic radius, penetration is refused, and the draws are deterministic.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/gripper_body.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/pad_press.hpp"
#include "tests/sim/test_pad_helpers.hpp"

namespace haptoscope::sim {
namespace {

constexpr int kPad = 5;  // middle finger (2), distal link

// The hand at the identity wrist pose with the middle finger straight (pad 5 at (-0.045, 0, 0.11),
// facing +x); the other fingers open (they spread away from the palm axis).
GripperState straight_middle_finger() {
  GripperState s;
  s.proximal[2] = 0.0;
  s.distal[2] = 0.0;
  return s;
}

// The middle finger with its distal joint flexed by 0.3 rad (a typical closed finger).
GripperState flexed_middle_finger() {
  GripperState s;
  s.proximal[2] = 0.0;
  s.distal[2] = 0.3;
  return s;
}

// A box in pad 5's frame whose face is parallel to the pad and `gap` in front of its foam base,
// 100 mm along the pad from 5 mm behind the pad centre towards the fingertip (the pad, centred over a
// first contact at its tip end, stays on the face, and the face stays clear of the proximal link,
// whose inner face rises in front of the distal pad's plane behind the distal joint), 40 mm across,
// 20 mm deep; clear of the palm and the open fingers.
Mesh box_in_front_of_pad(const Gripper& gripper, const GripperState& s, double gap) {
  Mesh box = make_box(Eigen::Vector3d(0.10, 0.04, 0.02));
  geometry::Pose T_pad_box = geometry::Pose::Identity();
  T_pad_box.translation() = Eigen::Vector3d(0.045, 0.0, gap + 0.01);
  return test::transform(box, gripper.T_eef_pad(kPad, s) * T_pad_box);
}

// The wrist turned about pad 5's centre by `angle` about `axis_pad` (in the pad frame), so that the
// pad meets the face tilted; about -y the fingertip end comes closer.
geometry::Pose wrist_tilted_about_pad(const Gripper& gripper, const GripperState& s, double angle,
                                      const Eigen::Vector3d& axis_pad) {
  const geometry::Pose T_pad = gripper.T_eef_pad(kPad, s);
  const Eigen::Vector3d c = T_pad.translation();
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = T_pad.linear() * Eigen::AngleAxisd(angle, axis_pad.normalized()).toRotationMatrix() *
               T_pad.linear().transpose();
  T.translation() = c - T.linear() * c;
  return T;
}

int sensels_over(const std::vector<double>& compressions, double c_min) {
  int n = 0;
  for (double c : compressions) n += c > c_min ? 1 : 0;
  return n;
}

// Analytic: a flat face parallel to the pad, pressed until the deepest sensel reaches the target
// compression, compresses EVERY sensel by exactly that much (all foam bases are at the same height).
// Tilted by 20 deg, the unpressed pad touches with one edge only.
TEST(PadPress, FlatFaceApproachedAlongItsNormalGivesAFullPatch) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState s = flexed_middle_finger();
  const RayCaster box(box_in_front_of_pad(gripper, s, 0.012));
  const sensor::SensorLayout& layout = gripper.pads()[kPad];
  ASSERT_FALSE(gripper_penetrates(gripper, s, box, geometry::Pose::Identity()));

  const geometry::Pose tilted = wrist_tilted_about_pad(gripper, s, 0.35, Eigen::Vector3d(0.0, -1.0, 0.0));
  const std::vector<double> before = pad_compressions(layout, tilted * gripper.T_eef_pad(kPad, s), box);
  const int grazing = sensels_over(before, 0.0);
  EXPECT_GT(grazing, 0);
  EXPECT_LT(grazing, 20);  // a tilted rigid pad touches with an edge

  PadPressOptions options;
  options.misalignment_sigma = 0.0;
  Rng rng(7);
  const std::optional<PadPress> pressed = press_pad(gripper, kPad, s, box, tilted, options, rng);
  ASSERT_TRUE(pressed.has_value());
  EXPECT_NEAR(pressed->turn, 0.35, 1e-6);  // the tilt axis is perpendicular to the pad normal
  const std::vector<double> after =
      pad_compressions(layout, pressed->T_world_eef * gripper.T_eef_pad(kPad, s), box);
  ASSERT_EQ(after.size(), 72u);
  for (double c : after) EXPECT_NEAR(c, options.target_compression, 1e-6);
  EXPECT_FALSE(gripper_penetrates(gripper, s, box, pressed->T_world_eef));
}

// Analytic: a flat pad pressed onto a sphere of radius R until the deepest sensel (the one nearest to
// the contact point, at in-plane distance r_min) is compressed by c* is compressed at in-plane
// distance r by c(r) = c* - (sag(r) - sag(r_min)) / z_max, sag(r) = R - sqrt(R^2 - r^2) (clamped at 0).
TEST(PadPress, SphereGivesTheAnalyticDisc) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState s = straight_middle_finger();
  const double R = 0.03;
  Mesh sphere = make_icosphere(R, 5);
  const Eigen::Vector3d centre(-0.045 + 0.006 + R, 0.0021, 0.1135);  // off the sensel grid's symmetry
  sphere = test::transform(sphere, geometry::Pose(Eigen::Translation3d(centre)));
  const RayCaster caster(sphere);
  const sensor::SensorLayout& layout = gripper.pads()[kPad];
  const geometry::Pose tilted = wrist_tilted_about_pad(gripper, s, 0.25, Eigen::Vector3d(0.3, 1.0, 0.0));
  PadPressOptions options;
  options.misalignment_sigma = 0.0;
  Rng rng(3);
  const std::optional<PadPress> pressed = press_pad(gripper, kPad, s, caster, tilted, options, rng);
  ASSERT_TRUE(pressed.has_value());
  const geometry::Pose T_world_pad = pressed->T_world_eef * gripper.T_eef_pad(kPad, s);
  const std::vector<double> c = pad_compressions(layout, T_world_pad, caster);
  // The pad normal points at the centre: the contact point is the centre's projection on the pad.
  const Eigen::Vector3d n = T_world_pad.linear().col(2);
  EXPECT_GT(n.dot((centre - T_world_pad.translation()).normalized()), 0.999);
  const Eigen::Vector3d local = T_world_pad.inverse() * centre;
  // The deepest sensel is the one nearest to the contact point (the pad centre lies between sensels).
  const auto sag = [&](double r) { return r < R ? R - std::sqrt(R * R - r * r) : R; };
  double r_min = 1.0;
  for (const Eigen::Vector2d& xy : layout.sensel_xy) r_min = std::min(r_min, (xy - local.head<2>()).norm());
  int analytic_contacts = 0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double r = (layout.sensel_xy[j] - local.head<2>()).norm();
    const double expected =
        std::max(0.0, options.target_compression - (sag(r) - sag(r_min)) / layout.foam_thickness);
    EXPECT_NEAR(c[j], expected, 0.02) << "sensel " << j << " at r = " << r;  // facets of the icosphere
    analytic_contacts += expected > 0.1 ? 1 : 0;
  }
  // r < sqrt(2 R d) for a depth d = 2.6 mm: a disc of ~12 mm radius, about 20 sensels at 5 mm pitch.
  EXPECT_GE(analytic_contacts, 15);
  EXPECT_GE(sensels_over(c, 0.1), analytic_contacts - 2);
}

// Pressing moves the whole hand along the pad normal: a wall just beyond the open fingers' reach on
// that side makes every adjusted pose penetrate, so the pad is not pressed.
TEST(PadPress, RefusesPosesThatPenetrate) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState s = flexed_middle_finger();
  double reach_x = 0.0;  // the hand's largest x at the identity wrist pose
  for (int finger = 0; finger < 3; ++finger)
    for (int link = 0; link < 2; ++link)
      for (const Eigen::Vector3d& p : link_box_samples(gripper.geometry(), link, 0.002, true))
        reach_x = std::max(reach_x, (gripper.T_eef_link(finger, link, s) * p).x());
  Mesh object = box_in_front_of_pad(gripper, s, 0.008);  // pressing needs 7 mm of travel (6.7 mm along +x)
  Mesh wall = make_box(Eigen::Vector3d(0.02, 0.40, 0.40));
  wall = test::transform(
      wall, geometry::Pose(Eigen::Translation3d(Eigen::Vector3d(reach_x + 0.003 + 0.01, 0.0, 0.1))));
  append_mesh(object, wall);
  const RayCaster caster(object);
  ASSERT_FALSE(gripper_penetrates(gripper, s, caster, geometry::Pose::Identity()));
  PadPressOptions options;
  options.misalignment_sigma = 0.0;
  Rng rng(1);
  EXPECT_FALSE(press_pad(gripper, kPad, s, caster, geometry::Pose::Identity(), options, rng).has_value());
  // Without the wall the same press succeeds.
  const RayCaster free_box(box_in_front_of_pad(gripper, s, 0.008));
  EXPECT_TRUE(press_pad(gripper, kPad, s, free_box, geometry::Pose::Identity(), options, rng).has_value());
}

TEST(PadPress, NoSurfaceWithinReachIsNotPressed) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState s = flexed_middle_finger();
  const RayCaster box(box_in_front_of_pad(gripper, s, 0.05));  // 5 cm in front: beyond foam + search distance
  Rng rng(1);
  EXPECT_FALSE(
      press_pad(gripper, kPad, s, box, geometry::Pose::Identity(), PadPressOptions{}, rng).has_value());
}

TEST(PadPress, SameSeedSamePoseAndTheMisalignmentIsSmall) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState s = flexed_middle_finger();
  const RayCaster box(box_in_front_of_pad(gripper, s, 0.012));
  const geometry::Pose tilted = wrist_tilted_about_pad(gripper, s, 0.3, Eigen::Vector3d(0.0, -1.0, 0.0));
  Rng a(11), b(11);
  const auto pa = press_pad(gripper, kPad, s, box, tilted, PadPressOptions{}, a);
  const auto pb = press_pad(gripper, kPad, s, box, tilted, PadPressOptions{}, b);
  ASSERT_TRUE(pa && pb);
  EXPECT_TRUE(pa->T_world_eef.isApprox(pb->T_world_eef, 0.0));
  // With the default residual misalignment (2 deg per axis) most of a flat face still compresses.
  const std::vector<double> c =
      pad_compressions(gripper.pads()[kPad], pa->T_world_eef * gripper.T_eef_pad(kPad, s), box);
  EXPECT_GE(sensels_over(c, 0.1), 36);
}

}  // namespace
}  // namespace haptoscope::sim
