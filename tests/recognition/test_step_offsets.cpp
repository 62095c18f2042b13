// Per-step EEF offsets (step_offsets.hpp): the MAP offset against hand-computed cases (a plane: the
// point-to-plane residual is exact whichever plane sample is nearest, so the answer is closed-form; a
// box corner: all three axes), independent steps, the pose, the guards, and PointSteps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/recognition/step_offsets.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

// Samples of the plane {x: x[axis] = 0} over [-half, half]^2 every `pitch`, normals +axis.
void add_plane(Cloud& pts, std::vector<Eigen::Vector3d>& normals, int axis, double half, double pitch) {
  const int n = static_cast<int>(std::lround(2.0 * half / pitch));
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      Vec3 p = Vec3::Zero();
      p[u] = -half + i * pitch;
      p[v] = -half + j * pitch;
      pts.push_back(p);
      normals.push_back(Eigen::Vector3d::Unit(axis));
    }
}

// A patch of `n` points on the plane z = 0 around (cx, cy), shifted by `e`.
void add_patch(Cloud& out, std::vector<int>& group, int g, double cx, double cy, int n, const Vec3& e) {
  for (int i = 0; i < n; ++i) {
    const double a = 0.0123 * i, r = 0.002 * (i % 5);
    out.push_back(Vec3(cx + r * std::cos(a * 50.0), cy + r * std::sin(a * 50.0), 0.0) + e);
    group.push_back(g);
  }
}

StepOffsetParams test_params() {
  StepOffsetParams p;
  p.sigma_eef = 0.01;
  p.sigma_point = 0.003;
  p.max_correspondence_distance = 0.03;
  p.iterations = 3;
  p.max_points_per_step = 0;  // every point (the closed forms below count them)
  return p;
}

TEST(StepOffsets, PlaneGivesTheClosedFormMapOffsetAlongTheNormalOnly) {
  Cloud pts;
  std::vector<Eigen::Vector3d> normals;
  add_plane(pts, normals, 2, 0.1, 0.002);
  const geometry::KdTree tree(pts);
  Cloud contact;
  std::vector<int> group;
  const Vec3 e(0.004, -0.007, 0.006);
  add_patch(contact, group, 0, 0.01, 0.02, 20, e);
  const StepOffsetParams p = test_params();
  const std::vector<Eigen::Vector3d> off =
      estimate_step_offsets(contact, group, 1, tree, normals, Pose::Identity(), p);
  ASSERT_EQ(off.size(), 1u);
  // (n nn^T + prior I) o = n nn^T (q - p), n = 20, nn^T = e_z e_z^T, (q - p)_z = -e_z for every point.
  const double prior = (p.sigma_point * p.sigma_point) / (p.sigma_eef * p.sigma_eef);
  EXPECT_NEAR(off[0].z(), -e.z() * 20.0 / (20.0 + prior), 1e-12);
  EXPECT_NEAR(off[0].x(), 0.0, 1e-12);  // the plane leaves x and y free: the prior keeps them at 0
  EXPECT_NEAR(off[0].y(), 0.0, 1e-12);
  // At most 12 points per step: 20 points, stride 2, 10 of them fitted.
  StepOffsetParams sub = p;
  sub.max_points_per_step = 12;
  const std::vector<Eigen::Vector3d> off_sub =
      estimate_step_offsets(contact, group, 1, tree, normals, Pose::Identity(), sub);
  EXPECT_NEAR(off_sub[0].z(), -e.z() * 10.0 / (10.0 + prior), 1e-12);
}

TEST(StepOffsets, EachStepGetsItsOwnOffsetAndThePoseIsRespected) {
  // A box corner (three orthogonal planes) constrains every axis; two steps with different errors.
  Cloud pts;
  std::vector<Eigen::Vector3d> normals;
  for (int axis = 0; axis < 3; ++axis) add_plane(pts, normals, axis, 0.05, 0.002);
  const geometry::KdTree tree(pts);
  // Object-frame patches: points on each of the three planes near the corner's three faces.
  const std::vector<Vec3> e_obj{Vec3(0.005, -0.004, 0.003), Vec3(-0.006, 0.002, -0.005)};
  Cloud contact_obj;
  std::vector<int> group;
  std::vector<int> per_axis_count(3, 0);
  for (int g = 0; g < 2; ++g)
    for (int axis = 0; axis < 3; ++axis)
      for (int i = 0; i < 10; ++i) {
        Vec3 q = Vec3::Constant(0.02 + 0.001 * i + 0.01 * g);  // inside every face, far from the edges
        q[axis] = 0.0;
        contact_obj.push_back(q + e_obj[static_cast<std::size_t>(g)]);
        group.push_back(g);
      }
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.3, -0.1, 0.8);
  Cloud contact;
  for (const Vec3& q : contact_obj) contact.push_back(T * q);
  const StepOffsetParams p = test_params();
  const std::vector<Eigen::Vector3d> off = estimate_step_offsets(contact, group, 2, tree, normals, T, p);
  ASSERT_EQ(off.size(), 2u);
  const double prior = (p.sigma_point * p.sigma_point) / (p.sigma_eef * p.sigma_eef);
  for (int g = 0; g < 2; ++g) {
    // 10 points per face: (10 I + prior I) o = -10 e in the object frame, o_world = R o.
    const Vec3 expected = T.linear() * (-e_obj[static_cast<std::size_t>(g)] * 10.0 / (10.0 + prior));
    EXPECT_LT((off[static_cast<std::size_t>(g)] - expected).norm(), 1e-9) << "step " << g;
  }
  // Applying the offsets takes the points back towards the surface.
  const Cloud corrected = apply_step_offsets(contact, group, off);
  double before = 0.0, after = 0.0;
  const Pose T_inv = T.inverse(Eigen::Isometry);
  for (std::size_t i = 0; i < contact.size(); ++i) {
    before += tree.nearest(T_inv * contact[i]).distance;
    after += tree.nearest(T_inv * corrected[i]).distance;
  }
  EXPECT_LT(after, 0.2 * before);
}

TEST(StepOffsets, GuardsGiveZeroOffsets) {
  Cloud pts;
  std::vector<Eigen::Vector3d> normals;
  add_plane(pts, normals, 2, 0.05, 0.002);
  const geometry::KdTree tree(pts);
  Cloud contact;
  std::vector<int> group;
  add_patch(contact, group, 0, 0.0, 0.0, 10, Vec3(0, 0, 0.05));  // 5 cm off: beyond the 3 cm pairs
  const StepOffsetParams p = test_params();
  EXPECT_EQ(estimate_step_offsets(contact, group, 1, tree, normals, Pose::Identity(), p)[0],
            Eigen::Vector3d::Zero());
  std::vector<int> short_group(group.begin(), group.end() - 1);
  const auto mismatch = estimate_step_offsets(contact, short_group, 1, tree, normals, Pose::Identity(), p);
  ASSERT_EQ(mismatch.size(), 1u);
  EXPECT_EQ(mismatch[0], Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> few_normals(normals.begin(), normals.end() - 1);
  EXPECT_EQ(estimate_step_offsets(contact, group, 1, tree, few_normals, Pose::Identity(), p)[0],
            Eigen::Vector3d::Zero());
  StepOffsetParams off = p;
  off.sigma_eef = 0.0;
  EXPECT_EQ(estimate_step_offsets(contact, group, 1, tree, normals, Pose::Identity(), off)[0],
            Eigen::Vector3d::Zero());
  // A group outside the range keeps its points where they are.
  const std::vector<int> bad(contact.size(), 7);
  const Cloud same = apply_step_offsets(contact, bad, std::vector<Eigen::Vector3d>{Vec3(1, 1, 1)});
  EXPECT_EQ(same, contact);
}

TEST(StepOffsets, PointStepsFollowTheAppendedVoxels) {
  PointSteps s;
  s.update(3, 0);
  s.update(3, 1);  // no new voxel: no group
  s.update(5, 2);
  EXPECT_EQ(s.steps(), (std::vector<int>{0, 0, 0, 2, 2}));
  EXPECT_EQ(s.groups_of_points(), (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_EQ(s.groups(), 2);
  s.update(2, 4);  // a smaller cloud: another cloud, start over
  EXPECT_EQ(s.steps(), (std::vector<int>{4, 4}));
  EXPECT_EQ(s.groups_of_points(), (std::vector<int>{0, 0}));
  EXPECT_EQ(s.groups(), 1);
}

}  // namespace
}  // namespace haptoscope::recognition
