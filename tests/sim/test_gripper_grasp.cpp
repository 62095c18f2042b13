// Approach until contact and CloseFingers on simple objects: contacts, limits, swept free space.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <set>

#include "core/sensor/sensor_model.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "tests/sim/test_pad_helpers.hpp"

namespace haptoscope::sim {
namespace {

// Highest EEF z of everything that can touch first when moving along +z: link box corners, sensel foam tops.
double highest_point(const Gripper& gripper, const GripperState& s) {
  double top = 0.0;  // the palm
  const GripperGeometry& g = gripper.geometry();
  for (int id = 0; id < 6; ++id) {
    const geometry::Pose T = gripper.T_eef_pad(id, s);
    const double half = 0.5 * (id % 2 == 0 ? g.proximal_length : g.distal_length);
    for (double x : {-half, half})
      for (double y : {-0.5 * g.link_width, 0.5 * g.link_width})
        for (double z : {-g.link_thickness, 0.0}) top = std::max(top, (T * Eigen::Vector3d(x, y, z)).z());
    const sensor::SensorLayout& pad = gripper.pads()[static_cast<std::size_t>(id)];
    for (const Eigen::Vector2d& xy : pad.sensel_xy)
      top = std::max(top, (T * Eigen::Vector3d(xy.x(), xy.y(), pad.foam_thickness)).z());
  }
  return top;
}

TEST(ApproachUntilContact, StopsWhereTheFirstBodyPointMeetsACeiling) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState open;
  const double H = 0.4;
  const geometry::Pose T_world_start = geometry::pose_from_xyz_rpy(0.1, 0.2, -0.3, 0.3, 0.2, 0.1);
  // A ceiling facing the gripper at EEF height H (off-centre so no probe ray runs along its diagonal).
  const Mesh ceiling = test::make_plane(Eigen::Vector3d(0.0131, 0.0077, H), -Eigen::Vector3d::UnitZ(), 1.0);
  const RayCaster caster(test::transform(ceiling, T_world_start));
  const std::optional<geometry::Pose> touch =
      approach_until_contact(gripper, open, caster, T_world_start, 1.0);
  ASSERT_TRUE(touch.has_value());
  const double travel = (T_world_start.inverse() * *touch).translation().z();
  EXPECT_NEAR(travel, H - highest_point(gripper, open), 1e-4);
  EXPECT_TRUE((T_world_start.inverse() * *touch).linear().isApprox(Eigen::Matrix3d::Identity()));
  // At the touch pose no sensel is compressed yet; a millimetre further, a pad or a link is in.
  for (int id = 0; id < 6; ++id)
    for (double c : pad_compressions(gripper.pads()[static_cast<std::size_t>(id)],
                                     *touch * gripper.T_eef_pad(id, open), caster))
      EXPECT_EQ(c, 0.0);
  // Not enough travel: nothing touched.
  EXPECT_FALSE(approach_until_contact(gripper, open, caster, T_world_start, 0.5 * travel).has_value());
}

// Open meshes (a cup's single-sided rim, a label) show the gripper back faces: those are surfaces
// to touch too, not a sign that the gripper starts inside the object.
TEST(ApproachUntilContact, SingleSidedSurfaceSeenFromBehindIsTouchedNotAtTheStart) {
  const Gripper gripper(sensor::PadKind::standard);
  const GripperState open;
  const double H = 0.4;
  const geometry::Pose T_world_start = geometry::pose_from_xyz_rpy(0.1, 0.2, -0.3, 0.3, 0.2, 0.1);
  // Same ceiling as above, but its normal points away from the gripper.
  const Mesh ceiling = test::make_plane(Eigen::Vector3d(0.0131, 0.0077, H), Eigen::Vector3d::UnitZ(), 1.0);
  const RayCaster caster(test::transform(ceiling, T_world_start));
  const auto touch = approach_until_contact(gripper, open, caster, T_world_start, 1.0);
  ASSERT_TRUE(touch.has_value());
  const double travel = (T_world_start.inverse() * *touch).translation().z();
  EXPECT_NEAR(travel, H - highest_point(gripper, open), 1e-4);
}

TEST(ApproachUntilContact, SphereOnTheAxisIsTouchedByThePalm) {
  const Gripper gripper(sensor::PadKind::standard);
  const double R = 0.04;
  const RayCaster sphere(make_icosphere(R, 4));  // centred at the world origin
  geometry::Pose start = geometry::Pose::Identity();
  start.translation() = Eigen::Vector3d(0.0, 0.0, -0.3);
  const auto touch = approach_until_contact(gripper, GripperState{}, sphere, start, 1.0);
  ASSERT_TRUE(touch.has_value());
  EXPECT_NEAR(touch->translation().z(), -R, 5e-4);
  // A sphere beside the path is missed.
  geometry::Pose beside = start;
  beside.translation().x() = 0.5;
  EXPECT_FALSE(approach_until_contact(gripper, GripperState{}, sphere, beside, 1.0).has_value());
}

struct GraspCase {
  const char* name;
  Mesh mesh;  // in the EEF frame (the EEF is the world frame here)
  // Signed distance of a point to the object's surface (> 0 outside).
  double (*distance)(const Eigen::Vector3d& p);
};

constexpr double kSphereR = 0.04;
constexpr double kCylinderR = 0.03;

double sphere_distance(const Eigen::Vector3d& p) {
  return (p - Eigen::Vector3d(0, 0, kSphereR + 0.002)).norm() - kSphereR;
}
double cylinder_distance(const Eigen::Vector3d& p) {
  // Upright (axis = the approach axis), from 2 mm to 122 mm in front of the palm.
  return std::max(p.head<2>().norm() - kCylinderR, std::abs(p.z() - 0.062) - 0.06);
}

std::vector<GraspCase> grasp_cases() {
  Mesh sphere = make_icosphere(kSphereR, 4);
  for (Eigen::Vector3d& v : sphere.vertices) v.z() += kSphereR + 0.002;
  return {{"sphere", sphere, &sphere_distance},
          {"cylinder",
           test::make_cylinder(Eigen::Vector3d(0, 0, 0.062), Eigen::Vector3d::UnitZ(), kCylinderR, 0.12, 128),
           &cylinder_distance}};
}

TEST(CloseFingers, ContactsOnSeveralPadsAndSweptFreeSpaceOutsideTheObject) {
  const Gripper gripper(sensor::PadKind::standard);
  for (const GraspCase& gc : grasp_cases()) {
    SCOPED_TRACE(gc.name);
    const RayCaster caster(gc.mesh);
    Rng rng(5);
    const auto t0 = std::chrono::steady_clock::now();
    const GraspOutcome out = close_fingers(gripper, GripperState{}, caster, geometry::Pose::Identity(),
                                           SenselNoise{}, CloseFingersOptions{}, rng);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty(std::string(gc.name) + "_seconds", std::to_string(seconds));
    ASSERT_EQ(out.images.size(), 6u);
    int pads_in_contact = 0;
    for (int id = 0; id < 6; ++id) {
      const sensor::TactileImage& image = out.images[static_cast<std::size_t>(id)];
      const sensor::SensorLayout& pad = gripper.pads()[static_cast<std::size_t>(id)];
      EXPECT_EQ(image.sensor_id, id);
      EXPECT_TRUE(image.T_world_sensor.isApprox(gripper.T_eef_pad(id, out.state)));
      EXPECT_EQ(image.joint_angles, gripper.finger_joint_angles(pad.finger, out.state));
      // Never bottomed out.
      for (double c : pad_compressions(pad, image.T_world_sensor, caster)) EXPECT_LT(c, 1.0);
      const geometry::Cloud points = sensor::contact_points_world(image, pad, sensor::SensorModelParams{});
      pads_in_contact += points.empty() ? 0 : 1;
      for (const Eigen::Vector3d& p : points) EXPECT_NEAR(gc.distance(p), 0.0, 3e-4);
    }
    EXPECT_GE(pads_in_contact, 3);
    EXPECT_GT(out.contact_sensels, 10);
    // Every finger moved in from the open state.
    for (int f = 0; f < 3; ++f)
      EXPECT_GT(out.state.proximal[static_cast<std::size_t>(f)], GripperState{}.proximal[0]);
    ASSERT_GT(out.swept_free_eef.size(), 100u);
    for (const Eigen::Vector3f& p : out.swept_free_eef) EXPECT_GT(gc.distance(p.cast<double>()), 0.0);
    // One sample per voxel of the spacing.
    const double s = CloseFingersOptions{}.free_space_spacing;
    std::set<std::array<long, 3>> voxels;
    for (const Eigen::Vector3f& p : out.swept_free_eef)
      voxels.insert({std::lround(std::floor(p.x() / s)), std::lround(std::floor(p.y() / s)),
                     std::lround(std::floor(p.z() / s))});
    EXPECT_EQ(voxels.size(), out.swept_free_eef.size());
  }
}

TEST(CloseFingers, TargetCompressionIsReachedOnTheStoppingPads) {
  const Gripper gripper(sensor::PadKind::standard);
  const GraspCase gc = grasp_cases()[0];
  const RayCaster caster(gc.mesh);
  CloseFingersOptions options;
  options.target_compression = 0.4;
  options.joint_step = 0.005;
  Rng rng(6);
  const GraspOutcome out =
      close_fingers(gripper, GripperState{}, caster, geometry::Pose::Identity(), SenselNoise{}, options, rng);
  for (int f = 0; f < 3; ++f) {
    double deepest = 0.0;
    for (int link = 0; link < 2; ++link) {
      const int id = 2 * f + link;
      for (double c : pad_compressions(gripper.pads()[static_cast<std::size_t>(id)],
                                       gripper.T_eef_pad(id, out.state), caster))
        deepest = std::max(deepest, c);
    }
    EXPECT_GE(deepest, options.target_compression) << "finger " << f;
    EXPECT_LT(deepest, 1.0) << "finger " << f;
  }
}

TEST(CloseFingers, WithoutAnObjectTheFingersCloseToTheirLimits) {
  const Gripper gripper(sensor::PadKind::standard);
  const RayCaster far_away(make_icosphere(0.02, 2));
  geometry::Pose T = geometry::Pose::Identity();
  T.translation() = Eigen::Vector3d(5.0, 0.0, 0.0);
  Rng rng(7);
  const GraspOutcome out =
      close_fingers(gripper, GripperState{}, far_away, T, SenselNoise{}, CloseFingersOptions{}, rng);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(out.state.proximal[static_cast<std::size_t>(f)], gripper.geometry().proximal_max, 1e-12);
    EXPECT_NEAR(out.state.distal[static_cast<std::size_t>(f)], gripper.geometry().distal_max, 1e-12);
  }
  EXPECT_EQ(out.contact_sensels, 0);
}

TEST(CloseFingers, SameSeedGivesBitIdenticalOutcomes) {
  const Gripper gripper(sensor::PadKind::hi_res);
  const GraspCase gc = grasp_cases()[1];
  const RayCaster caster(gc.mesh);
  SenselNoise noise;
  noise.sigma_x = noise.sigma_y = 0.001;
  noise.sigma_z = 0.0008;
  noise.signal_sigma = 0.005;
  GripperState start;
  start.base_rotation = 0.3;
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.01, -0.02, 0.0, 0.05, 0.0, 0.2);
  Rng a(9);
  Rng b(9);
  const GraspOutcome oa = close_fingers(gripper, start, caster, T, noise, CloseFingersOptions{}, a);
  const GraspOutcome ob = close_fingers(gripper, start, caster, T, noise, CloseFingersOptions{}, b);
  ASSERT_EQ(oa.images.size(), ob.images.size());
  for (std::size_t i = 0; i < oa.images.size(); ++i) {
    ASSERT_EQ(oa.images[i].signals.size(), ob.images[i].signals.size());
    EXPECT_EQ(std::memcmp(oa.images[i].signals.data(), ob.images[i].signals.data(),
                          oa.images[i].signals.size() * sizeof(float)),
              0);
  }
  EXPECT_EQ(oa.swept_free_eef, ob.swept_free_eef);
  EXPECT_EQ(oa.contact_sensels, ob.contact_sensels);
  EXPECT_DOUBLE_EQ(oa.state.base_rotation, 0.3);
}

}  // namespace
}  // namespace haptoscope::sim
