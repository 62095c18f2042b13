// The movable method's MAP motion estimate (motion_icp.hpp): a known motion is recovered where the
// points constrain it; the motion prior holds the directions a flat patch leaves free (where the
// point-to-plane data alone would take any value); the total pose-change limit holds.

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/kd_tree.hpp"
#include "core/recognition/motion_icp.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

// A known object-frame motion of 7-9 mm and 0.08 rad (about 1.5 sigma_t / sigma_r of the movable preset).
Pose known_motion() { return geometry::pose_from_xyz_rpy(0.006, -0.004, 0.003, 0.05, -0.04, 0.05); }

TEST(MotionIcp, RecoversAKnownMotionOfTheWholeObject) {
  const database::Database& db = small_database();
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(index_of(db, "blocks"))];
  const Pose before = random_pose(31);
  const Pose after = before * known_motion();
  const Cloud source = transformed(object_cloud(db, "blocks"), after);
  const MotionIcpParams params;  // sigma_t 1 cm, sigma_r 5 deg, sigma_point 3 mm
  const IcpResult r = align_motion_icp(source, o.fine_tree, o.model.fine_normals, before, params);
  const double start_error = pose_error(o.model.fine_points, after, before);
  const double error = pose_error(o.model.fine_points, after, r.T_world_object);
  std::printf("start %.2f mm -> %.2f mm in %d iterations\n", 1e3 * start_error, 1e3 * error, r.iterations);
  ASSERT_GT(start_error, 0.007);
  EXPECT_LT(error, 0.001);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.limited);
  // correction is the world-frame motion: T_result = correction * T_initial.
  EXPECT_TRUE((r.correction * before).matrix().isApprox(r.T_world_object.matrix(), 1e-12));
}

// A 20 x 20 cm plane z = 0 (2 mm grid, normals +z) and a 3 x 3 cm patch of it moved by 4 mm along the
// normal and 6 / 5 mm along the plane: only the normal component is in the data.
struct Plane {
  geometry::KdTree tree;
  std::vector<Eigen::Vector3d> normals;
};
Plane make_plane() {
  Cloud pts;
  for (int i = -50; i <= 50; ++i)
    for (int j = -50; j <= 50; ++j) pts.push_back(Vec3(0.002 * i, 0.002 * j, 0.0));
  const std::size_t n = pts.size();
  return {geometry::KdTree(std::move(pts)), std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::UnitZ())};
}

TEST(MotionIcp, PriorHoldsWhatAFlatPatchLeavesFree) {
  const Plane plane = make_plane();
  Cloud patch;
  for (int i = -7; i <= 7; ++i)
    for (int j = -7; j <= 7; ++j) patch.push_back(Vec3(0.002 * i + 0.001, 0.002 * j + 0.001, 0.004));
  // The world points lie 4 mm above the plane: the object (the plane) moved by +4 mm along z.
  const IcpResult r = align_motion_icp(patch, plane.tree, plane.normals, Pose::Identity(), MotionIcpParams{});
  const Vec3 t = r.T_world_object.translation();
  std::printf("estimate t = (%.3f, %.3f, %.3f) mm, rotation %.4f rad\n", 1e3 * t.x(), 1e3 * t.y(),
              1e3 * t.z(), geometry::rotation_angle(r.T_world_object.linear()));
  // The normal component from the data (the prior's pull on it is sigma_point^2 / sigma_t^2 / 225 points).
  EXPECT_NEAR(t.z(), 0.004, 0.0002);
  // The free directions (in-plane translation, rotation about the normal) stay at no motion.
  EXPECT_LT(t.head<2>().norm(), 1e-4);
  EXPECT_LT(geometry::rotation_angle(r.T_world_object.linear()), 0.005);
}

TEST(MotionIcp, CombinesDataAndPriorAsPrecisions) {
  // The object moved 3 mm along the normal of a flat patch: the estimate is the precision-weighted
  // combination of the data (n points of std dev sigma_point) and the prior (sigma_t), analytically.
  const Plane plane = make_plane();
  Cloud patch;
  for (int i = -5; i < 5; ++i)  // centred on the object's origin, between the plane's grid points
    for (int j = -5; j < 5; ++j) patch.push_back(Vec3(0.002 * i + 0.001, 0.002 * j + 0.001, -0.003));
  for (const double sp : {0.001, 0.003, 0.008}) {
    MotionIcpParams p;
    p.sigma_point = sp;
    const IcpResult r = align_motion_icp(patch, plane.tree, plane.normals, Pose::Identity(), p);
    // Prior and data combine as precisions: z = -3 mm * n / (n + sigma_point^2 / sigma_t^2).
    const double n = static_cast<double>(patch.size());
    const double expected = -0.003 * n / (n + (sp * sp) / (p.sigma_t * p.sigma_t));
    EXPECT_NEAR(r.T_world_object.translation().z(), expected, 5e-5) << "sigma_point " << sp;
    EXPECT_LT(r.T_world_object.translation().head<2>().norm(), 1e-4) << "sigma_point " << sp;
  }
}

TEST(MotionIcp, RespectsTheTotalPoseChangeLimit) {
  const database::Database& db = small_database();
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(index_of(db, "blocks"))];
  const Pose before = random_pose(32);
  // 2.5 cm motion, limit 1 cm / 0.05 rad.
  const Pose after = before * geometry::pose_from_xyz_rpy(0.025, 0.0, 0.0, 0.0, 0.0, 0.0);
  MotionIcpParams p;
  p.max_translation = 0.01;
  p.max_rotation = 0.05;
  p.sigma_t = 0.05;  // a weak prior, so the data pushes to the limit
  const IcpResult r = align_motion_icp(transformed(object_cloud(db, "blocks"), after), o.fine_tree,
                                       o.model.fine_normals, before, p);
  const Pose D = before.inverse(Eigen::Isometry) * r.T_world_object;
  EXPECT_LE(D.translation().norm(), 0.01 + 1e-9);
  EXPECT_LE(geometry::rotation_angle(D.linear()), 0.05 + 1e-9);
  EXPECT_GT(D.translation().norm(), 0.0099);
  EXPECT_TRUE(r.limited);
}

}  // namespace
}  // namespace haptoscope::recognition
