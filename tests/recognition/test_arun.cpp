// Arun SVD rigid fit against known transforms.
#include <gtest/gtest.h>

#include <random>

#include "core/recognition/arun.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

Pose random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  Pose T = Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Vec3(u(rng), u(rng), u(rng)) * 0.3;
  return T;
}

Cloud random_cloud(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Cloud c;
  for (int i = 0; i < n; ++i) c.emplace_back(u(rng), u(rng), u(rng));
  return c;
}

Cloud apply(const Pose& T, const Cloud& c) {
  Cloud out;
  for (const Vec3& p : c) out.push_back(T * p);
  return out;
}

TEST(Arun, NoiselessRandomTransformsAreExact) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose T = random_pose(rng);
    const int n = 3 + trial % 20;
    const Cloud src = random_cloud(rng, n, 0.1);
    const RigidFit fit = fit_rigid_transform(src, apply(T, src));
    ASSERT_TRUE(fit.ok()) << to_string(fit.status);
    EXPECT_LT((fit.T_target_source.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT(fit.rmse, 1e-9);
    EXPECT_NEAR(fit.T_target_source.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(Arun, CoplanarTripletsNeedTheReflectionFix) {
  // Three points always lie in a plane: without the fix, the SVD may return a reflection.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose T = random_pose(rng);
    const Cloud src = random_cloud(rng, 3, 0.05);
    const RigidFit fit = fit_rigid_transform(src, apply(T, src));
    ASSERT_TRUE(fit.ok());
    EXPECT_NEAR(fit.T_target_source.linear().determinant(), 1.0, 1e-12);
    EXPECT_LT((fit.T_target_source.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Arun, MirroredTargetGivesAProperRotation) {
  std::mt19937_64 rng(3);
  const Cloud src = random_cloud(rng, 30, 0.1);
  Cloud mirrored;
  for (const Vec3& p : src) mirrored.emplace_back(-p.x(), p.y(), p.z());
  const RigidFit fit = fit_rigid_transform(src, mirrored);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.T_target_source.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(geometry::is_valid_rigid(fit.T_target_source.matrix()));
}

// Least-squares reference: Gauss-Newton on SE(3) from the truth converges to the same optimum.
Pose least_squares_reference(const Cloud& src, const Cloud& dst, Pose T) {
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < src.size(); ++i) {
      const Vec3 p = T * src[i];
      const Vec3 r = p - dst[i];
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = Eigen::Matrix3d::Identity();
      J.rightCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // d(w x p)/dw = -[p]x
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    const Eigen::Matrix<double, 6, 1> dx = -JtJ.ldlt().solve(Jtr);
    Pose D = Pose::Identity();
    const Vec3 w = dx.tail<3>();
    if (w.norm() > 0) D.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    D.translation() = dx.head<3>();
    T = D * T;
  }
  return T;
}

double sum_sq(const Pose& T, const Cloud& src, const Cloud& dst) {
  double s = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) s += (T * src[i] - dst[i]).squaredNorm();
  return s;
}

TEST(Arun, NoisyMatchesTheLeastSquaresOptimum) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T = random_pose(rng);
    const Cloud src = random_cloud(rng, 50, 0.1);
    Cloud dst = apply(T, src);
    for (Vec3& p : dst) p += Vec3(noise(rng), noise(rng), noise(rng));
    const RigidFit fit = fit_rigid_transform(src, dst);
    ASSERT_TRUE(fit.ok());
    const Pose ref = least_squares_reference(src, dst, T);
    EXPECT_LT((fit.T_target_source.matrix() - ref.matrix()).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LE(sum_sq(fit.T_target_source, src, dst), sum_sq(T, src, dst) + 1e-15);
    EXPECT_NEAR(fit.rmse, std::sqrt(sum_sq(fit.T_target_source, src, dst) / 50.0), 1e-12);
    EXPECT_LT((fit.T_target_source.translation() - T.translation()).norm(), 0.003);
  }
}

TEST(Arun, DegenerateInputIsReported) {
  const Cloud collinear = {Vec3(0, 0, 0), Vec3(0.01, 0.02, 0.03), Vec3(0.02, 0.04, 0.06),
                           Vec3(-0.05, -0.1, -0.15)};
  std::mt19937_64 rng(1);
  const Pose T = random_pose(rng);
  EXPECT_EQ(fit_rigid_transform(collinear, apply(T, collinear)).status, RigidFitStatus::degenerate);
  const Cloud same(4, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(fit_rigid_transform(same, apply(T, same)).status, RigidFitStatus::degenerate);
  const Cloud two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_EQ(fit_rigid_transform(two, two).status, RigidFitStatus::too_few_points);
  EXPECT_EQ(fit_rigid_transform(collinear, two).status, RigidFitStatus::size_mismatch);
  const RigidFit bad = fit_rigid_transform(collinear, apply(T, collinear));
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(bad.T_target_source.matrix().isIdentity());
  EXPECT_STREQ(to_string(RigidFitStatus::degenerate), "degenerate (collinear or coincident points)");
}

}  // namespace
}  // namespace haptoscope::recognition
