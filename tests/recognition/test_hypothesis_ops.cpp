// The culled free-space evaluation (PointGrid) is bit-identical to visiting every free-space point,
// and field_ops() is the DistanceField evaluation and the lean ICP.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/geometry/distance_field.hpp"
#include "core/geometry/point_grid.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/icp.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

// A 6 x 4 x 3 cm box surface every 2 mm (object frame).
Cloud box_surface() {
  Cloud c;
  const Vec3 half(0.03, 0.02, 0.015);
  for (double x = -half.x(); x <= half.x() + 1e-9; x += 0.002)
    for (double y = -half.y(); y <= half.y() + 1e-9; y += 0.002)
      for (double z = -half.z(); z <= half.z() + 1e-9; z += 0.002) {
        const bool on = std::abs(std::abs(x) - half.x()) < 1e-9 || std::abs(std::abs(y) - half.y()) < 1e-9 ||
                        std::abs(std::abs(z) - half.z()) < 1e-9;
        if (on) c.emplace_back(x, y, z);
      }
  return c;
}

// A 4 cm free-space lattice over a 1 m box around the world origin (like PC_free,t) and contact points.
struct Scene {
  geometry::KdTree tree{box_surface()};
  geometry::DistanceField field{tree, geometry::DistanceFieldParams{}};
  Cloud free, contact;
  std::vector<Pose> poses;
  Scene() {
    for (double x = -0.5; x <= 0.5; x += 0.04)
      for (double y = -0.5; y <= 0.5; y += 0.04)
        for (double z = -0.5; z <= 0.5; z += 0.04) free.emplace_back(x + 0.013, y - 0.007, z + 0.002);
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<std::size_t> pick(0, tree.size() - 1);
    for (int i = 0; i < 200; ++i) contact.push_back(tree.points()[pick(rng)]);
    std::uniform_real_distribution<double> u(-0.3, 0.3), a(-3.0, 3.0);
    for (int i = 0; i < 60; ++i)
      poses.push_back(geometry::pose_from_xyz_rpy(u(rng), u(rng), u(rng), a(rng), a(rng), a(rng)));
    poses.push_back(Pose::Identity());
    poses.push_back(geometry::pose_from_xyz_rpy(3.0, 0, 0, 0, 0, 0));  // far outside the free-space box
  }
};

void expect_bit_identical(const Evaluation& a, const Evaluation& b) {
  EXPECT_EQ(a.weight, b.weight);
  EXPECT_EQ(a.wt_cont, b.wt_cont);
  EXPECT_EQ(a.wt_free, b.wt_free);
  EXPECT_EQ(a.log_weight, b.log_weight);
  EXPECT_EQ(a.mean_contact_error, b.mean_contact_error);
  EXPECT_EQ(a.free_error_sum, b.free_error_sum);
  EXPECT_EQ(a.contact_points, b.contact_points);
  EXPECT_EQ(a.free_points, b.free_points);
  EXPECT_EQ(a.outliers, b.outliers);
}

TEST(HypothesisOps, CulledFreeSpaceEvaluationIsBitIdentical) {
  const Scene sc;
  const geometry::PointGrid grid(sc.free, 0.04);
  const EvaluationParams params;
  int with_free_error = 0;
  for (const Pose& T : sc.poses) {
    Cloud contact;
    for (const Vec3& p : sc.contact) contact.push_back(T * p);
    const Evaluation all = evaluate(T, contact, sc.free, sc.field, params);
    const Evaluation culled = evaluate(T, contact, sc.free, grid, sc.field, params);
    expect_bit_identical(all, culled);
    with_free_error += all.free_error_sum > 0.0 ? 1 : 0;
  }
  EXPECT_GT(with_free_error, 20);  // the test does exercise Eq 5.3 terms, not only zeros
}

TEST(HypothesisOps, CullingFallsBackWhenTheMarginBoundFails) {
  const Scene sc;
  const geometry::PointGrid grid(sc.free, 0.04);
  EvaluationParams params;
  params.d_thresh = 0.05;  // > margin (3 cm): points outside the field box may contribute
  for (const Pose& T : sc.poses)
    expect_bit_identical(evaluate(T, sc.contact, sc.free, sc.field, params),
                         evaluate(T, sc.contact, sc.free, grid, sc.field, params));
  params = EvaluationParams{};
  params.use_free_space = false;
  expect_bit_identical(evaluate(sc.poses[0], sc.contact, sc.free, sc.field, params),
                       evaluate(sc.poses[0], sc.contact, sc.free, grid, sc.field, params));
}

TEST(HypothesisOps, FieldOpsIsTheFieldEvaluationAndTheLeanIcp) {
  database::Database db;
  db.objects.emplace_back();
  db.objects[0].fine_tree = geometry::KdTree(box_surface());
  db.objects[0].model.distance_field = geometry::DistanceField(db.objects[0].fine_tree, {});
  const Scene sc;
  const geometry::PointGrid grid(sc.free, 0.04);
  const Pose T = geometry::pose_from_xyz_rpy(0.05, -0.02, 0.01, 0.2, 0.1, -0.3);
  Cloud contact;
  for (const Vec3& p : sc.contact) contact.push_back(T * p);
  const EvaluationParams params;
  const HypothesisOps& ops = field_ops();
  expect_bit_identical(ops.evaluate(db, 0, T, {contact, sc.free, &grid}, params),
                       evaluate(T, contact, sc.free, db.objects[0].model.distance_field, params));
  expect_bit_identical(ops.evaluate(db, 0, T, {contact, sc.free, nullptr}, params),
                       evaluate(T, contact, sc.free, db.objects[0].model.distance_field, params));
  const Pose start = geometry::pose_from_xyz_rpy(0.004, 0.003, -0.002, 0.03, -0.02, 0.04) * T;
  const IcpParams icp;
  const IcpResult a = ops.refine(db, 0, contact, start, icp);
  const IcpResult b = align_icp(contact, db.objects[0].fine_tree, start, icp);
  EXPECT_TRUE(a.T_world_object.isApprox(b.T_world_object, 0.0));
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(HypothesisOps, ClampPoseChangeLimitsTranslationAndRotation) {
  IcpParams p;
  p.max_translation = 0.02;
  p.max_rotation = 0.2;
  Pose D = geometry::pose_from_xyz_rpy(0.03, 0.04, 0.0, 0.0, 0.0, 0.5);
  EXPECT_TRUE(clamp_pose_change(D, p));
  EXPECT_NEAR(D.translation().norm(), 0.02, 1e-12);
  EXPECT_NEAR(geometry::rotation_angle(D.linear()), 0.2, 1e-12);
  EXPECT_NEAR(D.translation().x() / D.translation().y(), 0.75, 1e-12);  // same direction
  Pose small = geometry::pose_from_xyz_rpy(0.001, 0.0, 0.0, 0.0, 0.05, 0.0);
  const Pose before = small;
  EXPECT_FALSE(clamp_pose_change(small, p));
  EXPECT_TRUE(small.isApprox(before, 0.0));
}

}  // namespace
}  // namespace haptoscope::recognition
