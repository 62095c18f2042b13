// Lean ICP: convergence from a perturbed pose, the maximum pose change, identity, determinism, the
// point-motion stopping rule (analytic bound and brute force over the source points).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/recognition/icp.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

constexpr double kDeg = std::numbers::pi / 180.0;

// Fibonacci-sampled ellipsoid surface (semi-axes a, b, c) about `centre`, about `n` points.
void add_ellipsoid(Cloud& out, const Vec3& centre, double a, double b, double c, int n) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    out.push_back(centre + Vec3(a * r * std::cos(golden * i), b * r * std::sin(golden * i), c * z));
  }
}

// A non-symmetric object (object frame): a tri-axial ellipsoid with an off-centre bump, ~1.5 mm spacing.
const geometry::KdTree& object_tree() {
  static const geometry::KdTree tree = [] {
    Cloud c;
    add_ellipsoid(c, Vec3::Zero(), 0.06, 0.04, 0.025, 12000);
    add_ellipsoid(c, Vec3(0.03, 0.02, 0.02), 0.015, 0.015, 0.015, 1200);
    return geometry::KdTree(std::move(c));
  }();
  return tree;
}

const Pose& truth() {
  static const Pose T = geometry::pose_from_xyz_rpy(0.5, 0.1, 0.3, 0.2, -0.4, 0.9);
  return T;
}

// A noiseless partial view (x > -0.01 in the object frame, ~300 points) in the world frame.
Cloud partial_world() {
  Cloud out;
  const Cloud& pts = object_tree().points();
  for (std::size_t i = 0; i < pts.size(); i += 17) {
    if (pts[i].x() > -0.01) out.push_back(truth() * pts[i]);
  }
  return out;
}

Pose perturb(const Pose& T, const Vec3& dt, const Vec3& axis, double angle) {
  Pose D = Pose::Identity();
  D.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  D.translation() = dt;
  return T * D;  // in the object frame
}

double translation_error(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }
double rotation_error(const Pose& a, const Pose& b) {
  return geometry::rotation_angle(a.linear().transpose() * b.linear());
}

TEST(Icp, ConvergesFromAPerturbedPose) {
  const Cloud source = partial_world();
  ASSERT_GT(source.size(), 250u);
  IcpParams params;
  params.max_iterations = 200;
  params.convergence = 1e-9;
  const Vec3 dirs[] = {Vec3(1, 0, 0), Vec3(0, 1, 1), Vec3(-1, 2, 0.5), Vec3(1, -1, -1)};
  for (const Vec3& d : dirs) {
    const Pose start =
        perturb(truth(), 0.005 * d.normalized(), Vec3(d.z(), d.x(), -d.y()) + Vec3(0, 0, 0.1), 5.0 * kDeg);
    const IcpResult r = align_icp(source, object_tree(), start, params);
    EXPECT_LT(translation_error(r.T_world_object, truth()), 1e-4) << d.transpose();
    EXPECT_LT(rotation_error(r.T_world_object, truth()), 0.1 * kDeg) << d.transpose();
    EXPECT_TRUE(r.converged);
    EXPECT_FALSE(r.limited);
    EXPECT_EQ(r.correspondences, static_cast<int>(source.size()));
    EXPECT_LT(r.rmse, 1e-4);
    EXPECT_LT(((r.correction * start).matrix() - r.T_world_object.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Icp, RespectsTheMaximumTranslation) {
  const Cloud source = partial_world();
  IcpParams params;
  params.max_iterations = 50;
  params.max_correspondence_distance = 0.2;
  params.max_translation = 0.01;
  Pose start = truth();
  start.translation() += Vec3(0.03, -0.04, 0.0);  // 5 cm off
  const IcpResult r = align_icp(source, object_tree(), start, params);
  EXPECT_NEAR(translation_error(r.T_world_object, start), 0.01, 1e-9);
  EXPECT_LE(rotation_error(r.T_world_object, start), params.max_rotation + 1e-9);
  EXPECT_TRUE(r.limited);
  EXPECT_GT(translation_error(r.T_world_object, truth()), 0.03);  // stayed in its neighbourhood
  // It moved towards the truth.
  EXPECT_LT(translation_error(r.T_world_object, truth()), translation_error(start, truth()));
}

TEST(Icp, RespectsTheMaximumRotation) {
  const Cloud source = partial_world();
  IcpParams params;
  params.max_iterations = 50;
  params.max_rotation = 5.0 * kDeg;
  const Pose start = perturb(truth(), Vec3::Zero(), Vec3(0.3, 1, 0.2), 20.0 * kDeg);
  const IcpResult r = align_icp(source, object_tree(), start, params);
  EXPECT_NEAR(rotation_error(r.T_world_object, start), 5.0 * kDeg, 1e-9);
  EXPECT_LE(translation_error(r.T_world_object, start), params.max_translation + 1e-12);
  EXPECT_TRUE(r.limited);
}

TEST(Icp, ZeroLimitsKeepThePose) {
  const Cloud source = partial_world();
  IcpParams params;
  params.max_translation = 0.0;
  params.max_rotation = 0.0;
  const Pose start = perturb(truth(), Vec3(0.003, 0, 0), Vec3::UnitZ(), 2.0 * kDeg);
  const IcpResult r = align_icp(source, object_tree(), start, params);
  EXPECT_LT((r.T_world_object.matrix() - start.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(r.limited);
  EXPECT_TRUE(r.converged);
}

TEST(Icp, IdentityWhenAlreadyAligned) {
  const Cloud source = partial_world();
  const IcpResult r = align_icp(source, object_tree(), truth(), IcpParams{});
  EXPECT_LT((r.T_world_object.matrix() - truth().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.correction.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.limited);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT(r.rmse, 1e-12);
}

TEST(Icp, Deterministic) {
  const Cloud source = partial_world();
  const Pose start = perturb(truth(), Vec3(0.004, -0.002, 0.003), Vec3(1, 1, 0), 4.0 * kDeg);
  const IcpResult a = align_icp(source, object_tree(), start, IcpParams{});
  const IcpResult b = align_icp(source, object_tree(), start, IcpParams{});
  EXPECT_EQ(a.T_world_object.matrix(), b.T_world_object.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.rmse, b.rmse);
}

TEST(Icp, DegenerateInputsKeepTheInitialPose) {
  const Pose start = truth();
  const IcpResult empty = align_icp({}, object_tree(), start, IcpParams{});
  EXPECT_EQ(empty.iterations, 0);
  EXPECT_FALSE(empty.converged);
  EXPECT_EQ(empty.T_world_object.matrix(), start.matrix());
  // Every source point too far for a correspondence.
  const Cloud far = {Vec3(10, 0, 0), Vec3(10, 1, 0), Vec3(10, 0, 1)};
  const IcpResult none = align_icp(far, object_tree(), start, IcpParams{});
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.correspondences, 0);
  EXPECT_EQ(none.T_world_object.matrix(), start.matrix());
}

TEST(Icp, ParamsFromRecognitionParams) {
  RecognitionParams p;
  p.icp_max_iterations = 7;
  p.icp_max_translation = 0.011;
  const IcpParams ip = icp_params(p);
  EXPECT_EQ(ip.max_iterations, 7);
  EXPECT_DOUBLE_EQ(ip.max_translation, 0.011);
  EXPECT_DOUBLE_EQ(ip.max_rotation, p.icp_max_rotation);
  EXPECT_DOUBLE_EQ(ip.max_correspondence_distance, p.icp_max_correspondence);
  EXPECT_DOUBLE_EQ(ip.convergence, p.icp_convergence);
  EXPECT_FALSE(ip.final_statistics);  // the methods use the pose only
}

// Brute force: the largest |W p - p| over the points.
double brute_max_motion(const Pose& W, const Cloud& points) {
  double m = 0.0;
  for (const Vec3& p : points) m = std::max(m, (W * p - p).norm());
  return m;
}

TEST(IcpStoppingRule, MaxPointMotionIsExactForRotationsAboutTheCentreAndTranslations) {
  const Vec3 centre(0.4, -0.2, 0.1);
  const double radius = 0.07;
  // Points on the circle of `radius` about `centre` perpendicular to the z axis: a rotation by theta
  // about the z axis through the centre moves each of them by exactly 2 sin(theta / 2) radius.
  Cloud circle;
  for (int k = 0; k < 36; ++k)
    circle.push_back(centre + radius * Vec3(std::cos(k * 10.0 * kDeg), std::sin(k * 10.0 * kDeg), 0.0));
  const double theta = 0.3 * kDeg;
  Pose W = Pose::Identity();
  W.linear() = Eigen::AngleAxisd(theta, Vec3::UnitZ()).toRotationMatrix();
  W.translation() = centre - W.linear() * centre;  // about the centre
  EXPECT_NEAR(max_point_motion(W, centre, radius), 2.0 * std::sin(0.5 * theta) * radius, 1e-15);
  EXPECT_NEAR(brute_max_motion(W, circle), max_point_motion(W, centre, radius), 1e-12);
  // A pure translation moves every point by its length.
  Pose shift = Pose::Identity();
  shift.translation() = Vec3(3e-5, -4e-5, 0.0);
  EXPECT_NEAR(max_point_motion(shift, centre, radius), 5e-5, 1e-15);
  EXPECT_NEAR(brute_max_motion(shift, circle), 5e-5, 1e-15);
}

TEST(IcpStoppingRule, MaxPointMotionBoundsEveryPoint) {
  const Cloud source = partial_world();
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : source) centre += p;
  centre /= static_cast<double>(source.size());
  double radius = 0.0;
  for (const Vec3& p : source) radius = std::max(radius, (p - centre).norm());
  for (int k = 0; k < 20; ++k) {
    const Pose W =
        geometry::pose_from_xyz_rpy(1e-4 * std::sin(k), 2e-4 * std::cos(3 * k), -1e-4 * k / 20.0,
                                    0.01 * std::sin(2 * k), -0.004 * k / 20.0, 0.002 * std::cos(k));
    const double bound = max_point_motion(W, centre, radius);
    const double brute = brute_max_motion(W, source);
    EXPECT_GE(bound, brute - 1e-15) << k;
    EXPECT_LE(bound, brute + 2.0 * std::sin(0.5 * geometry::rotation_angle(W.linear())) * radius + 1e-15)
        << k;
  }
}

TEST(IcpStoppingRule, StopsAtTheFirstIterationThatMovesNoPointFartherThanTheThreshold) {
  const Cloud source = partial_world();
  const Pose start = perturb(truth(), Vec3(0.004, -0.002, 0.003), Vec3(1, 1, 0), 4.0 * kDeg);
  for (const double threshold : {1e-3, 1e-4, 1e-5}) {
    IcpParams params;
    params.max_iterations = 100;
    params.convergence = threshold;
    std::vector<IcpIterationTrace> trace;
    const IcpResult r = align_icp(source, object_tree(), start, params, &trace);
    ASSERT_EQ(static_cast<int>(trace.size()), r.iterations);
    ASSERT_TRUE(r.converged) << threshold;
    for (std::size_t i = 0; i + 1 < trace.size(); ++i) EXPECT_GT(trace[i].max_point_motion, threshold) << i;
    EXPECT_LE(trace.back().max_point_motion, threshold);
    // The trace's figure bounds the real motion of every source point in the last iteration: replay
    // the same call one iteration shorter and compare the two poses point by point.
    if (r.iterations >= 2) {
      IcpParams shorter = params;
      shorter.max_iterations = r.iterations - 1;
      const IcpResult before = align_icp(source, object_tree(), start, shorter);
      const Pose W = before.T_world_object * r.T_world_object.inverse(Eigen::Isometry);
      EXPECT_LE(brute_max_motion(W, source), trace.back().max_point_motion + 1e-15);
    }
  }
  // A looser threshold never needs more iterations.
  IcpParams loose, tight;
  loose.max_iterations = tight.max_iterations = 100;
  loose.convergence = 1e-3;
  tight.convergence = 1e-5;
  EXPECT_LE(align_icp(source, object_tree(), start, loose).iterations,
            align_icp(source, object_tree(), start, tight).iterations);
}

TEST(IcpStoppingRule, ZeroThresholdRunsEveryIterationFromAPerturbedPose) {
  const Cloud source = partial_world();
  const Pose start = perturb(truth(), Vec3(0.004, -0.002, 0.003), Vec3(1, 1, 0), 4.0 * kDeg);
  IcpParams params;
  params.max_iterations = 6;
  params.convergence = 0.0;
  const IcpResult r = align_icp(source, object_tree(), start, params);
  EXPECT_EQ(r.iterations, 6);
  EXPECT_FALSE(r.converged);
}

TEST(Icp, FinalStatisticsOffGivesTheSamePose) {
  const Cloud source = partial_world();
  const Pose start = perturb(truth(), Vec3(0.004, -0.002, 0.003), Vec3(1, 1, 0), 4.0 * kDeg);
  IcpParams with, without;
  without.final_statistics = false;
  const IcpResult a = align_icp(source, object_tree(), start, with);
  const IcpResult b = align_icp(source, object_tree(), start, without);
  EXPECT_EQ(a.T_world_object.matrix(), b.T_world_object.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_GT(a.correspondences, 0);
  EXPECT_EQ(b.correspondences, 0);
  EXPECT_EQ(b.rmse, 0.0);
}

}  // namespace
}  // namespace haptoscope::recognition
