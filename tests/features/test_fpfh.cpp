// Normals and FPFH on analytic surfaces: planes vs spheres, sampling independence, determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>

#include "core/features/fpfh.hpp"

namespace haptoscope::features {
namespace {

using geometry::Cloud;
using geometry::Vec3;

constexpr double kSpacing = 0.002;
constexpr double kNormalRadius = 0.007;
constexpr double kFeatureRadius = 0.010;

Eigen::Isometry3d random_pose(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  T.translation() = 0.1 * Vec3(g(rng), g(rng), g(rng));
  return T;
}

// Square plane patch of half-size 3 cm at ~2 mm spacing; jitter > 0 perturbs the grid in-plane.
Cloud plane_patch(double jitter, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  Cloud c;
  for (double x = -0.03; x <= 0.03 + 1e-9; x += kSpacing) {
    for (double y = -0.03; y <= 0.03 + 1e-9; y += kSpacing) c.emplace_back(x + u(rng), y + u(rng), 0.0);
  }
  return c;
}

// Sphere of radius 3 cm, Fibonacci sampling with n points (n ~ 2800 gives ~2 mm spacing).
Cloud sphere(int n, double radius = 0.03) {
  Cloud c;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    c.push_back(radius * Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z));
  }
  return c;
}

Cloud transformed(const Cloud& c, const Eigen::Isometry3d& T) {
  Cloud out;
  for (const Vec3& p : c) out.push_back(T * p);
  return out;
}

int nearest_index(const Cloud& c, const Vec3& q) {
  int best = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if ((c[i] - q).squaredNorm() < (c[static_cast<std::size_t>(best)] - q).squaredNorm())
      best = static_cast<int>(i);
  }
  return best;
}

// Feature of the point nearest `centre`, with normals flipped towards `viewpoints`.
Fpfh centre_feature(const Cloud& c, const Vec3& centre, const Cloud& viewpoints, int threads = 1) {
  const auto normals = estimate_normals(c, kNormalRadius, viewpoints, threads);
  return compute_fpfh(c, normals, kFeatureRadius, {nearest_index(c, centre)}, threads).at(0);
}

TEST(Normals, PlaneTowardsViewpointSphereAwayFromCentroid) {
  const Cloud plane = plane_patch(0.0003, 1);
  const auto n_plane = estimate_normals(plane, kNormalRadius, {Vec3(0, 0, -1)});
  for (const auto& n : n_plane) EXPECT_NEAR(n.z(), -1.0, 1e-6);
  const Cloud ball = sphere(2800);
  const auto n_ball = estimate_normals(ball, kNormalRadius);
  for (std::size_t i = 0; i < ball.size(); ++i) EXPECT_GT(n_ball[i].dot(ball[i].normalized()), 0.99);
  // One viewpoint per point: each normal points to its own viewpoint.
  Cloud vps(plane.size(), Vec3(0, 0, 1));
  for (std::size_t i = 0; i < vps.size(); i += 2) vps[i] = Vec3(0, 0, -1);
  const auto n_each = estimate_normals(plane, kNormalRadius, vps);
  for (std::size_t i = 0; i < plane.size(); ++i) EXPECT_NEAR(n_each[i].z(), vps[i].z(), 1e-6);
}

TEST(Normals, IsolatedPointGetsZeroNormal) {
  Cloud c = plane_patch(0.0, 2);
  c.emplace_back(1.0, 1.0, 1.0);
  const auto n = estimate_normals(c, kNormalRadius, {Vec3(0, 0, 1)});
  EXPECT_EQ(n.back(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(n.front().norm(), 1.0, 1e-9);
  EXPECT_THROW((void)estimate_normals(c, kNormalRadius, Cloud(2)), std::invalid_argument);
}

TEST(Fpfh, PlaneAndSphereAreFartherApartThanTwoSamplingsOfEach) {
  const Vec3 up(0, 0, 1);
  const Fpfh plane_a = centre_feature(plane_patch(0.0, 3), Vec3::Zero(), {up});
  // Another sampling (jittered grid), moved rigidly: FPFH is invariant to the pose.
  const Eigen::Isometry3d T = random_pose(4);
  const Fpfh plane_b = centre_feature(transformed(plane_patch(0.0006, 5), T), T * Vec3::Zero(), {T * up});
  const Fpfh sphere_a = centre_feature(sphere(2800), Vec3(0, 0, 0.03), {});
  const Eigen::Isometry3d S = random_pose(6);
  const Fpfh sphere_b =
      centre_feature(transformed(sphere(2500), S), S * Vec3(0.03, 0, 0), {S * Vec3::Zero()});
  // Viewpoint at the centre flips normals inwards: FPFH angles are sign-consistent, so flip the
  // second sphere's normals outwards instead for a like-for-like comparison.
  const Fpfh sphere_b_out = [&] {
    const Cloud c = transformed(sphere(2500), S);
    auto normals = estimate_normals(c, kNormalRadius, {});
    return compute_fpfh(c, normals, kFeatureRadius, {nearest_index(c, S * Vec3(0.03, 0, 0))}).at(0);
  }();
  (void)sphere_b;

  const double planes = feature_distance(plane_a, plane_b);
  const double spheres = feature_distance(sphere_a, sphere_b_out);
  const double cross =
      std::min({feature_distance(plane_a, sphere_a), feature_distance(plane_b, sphere_a),
                feature_distance(plane_a, sphere_b_out), feature_distance(plane_b, sphere_b_out)});
  RecordProperty("plane_plane", std::to_string(planes));
  RecordProperty("sphere_sphere", std::to_string(spheres));
  RecordProperty("plane_sphere_min", std::to_string(cross));
  EXPECT_LT(planes, 0.5 * cross) << "plane-plane " << planes << " plane-sphere " << cross;
  EXPECT_LT(spheres, 0.5 * cross) << "sphere-sphere " << spheres << " plane-sphere " << cross;
  // FPFH sub-histograms each sum to ~100.
  for (int s = 0; s < 3; ++s) {
    double sum = 0.0;
    for (int b = 0; b < 11; ++b) sum += plane_a[static_cast<std::size_t>(s * 11 + b)];
    EXPECT_NEAR(sum, 100.0, 0.5);
  }
}

TEST(Fpfh, SmallerSphereIsFartherFromPlaneThanLargerSphere) {
  const Fpfh plane = centre_feature(plane_patch(0.0, 7), Vec3::Zero(), {Vec3(0, 0, 1)});
  const Fpfh r3 = centre_feature(sphere(2800, 0.03), Vec3(0, 0, 0.03), {});
  const Fpfh r10 = centre_feature(sphere(31000, 0.10), Vec3(0, 0, 0.10), {});
  EXPECT_LT(feature_distance(plane, r10), feature_distance(plane, r3));
}

bool bit_identical(const std::vector<Fpfh>& a, const std::vector<Fpfh>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Fpfh)) == 0;
}

TEST(Fpfh, DeterministicAcrossRunsAndThreadCounts) {
  const Cloud c = transformed(sphere(2800), random_pose(8));
  FeatureParams one;
  one.normal_radius = kNormalRadius;
  one.feature_radius = kFeatureRadius;
  one.threads = 1;
  FeatureParams two = one;
  two.threads = 2;
  const auto a = compute_fpfh(c, one);
  const auto b = compute_fpfh(c, one);
  const auto t = compute_fpfh(c, two);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_TRUE(bit_identical(a, b));
  EXPECT_TRUE(bit_identical(a, t)) << "PCL's OMP estimators compute every point independently";
}

TEST(Fpfh, QueryIndicesSelectAndOrder) {
  const Cloud c = sphere(1500);
  const auto normals = estimate_normals(c, kNormalRadius);
  const auto all = compute_fpfh(c, normals, kFeatureRadius);
  const auto some = compute_fpfh(c, normals, kFeatureRadius, {700, 3, 700});
  ASSERT_EQ(some.size(), 3u);
  for (int d = 0; d < kFpfhSize; ++d) {
    EXPECT_FLOAT_EQ(some[0][static_cast<std::size_t>(d)], all[700][static_cast<std::size_t>(d)]);
    EXPECT_FLOAT_EQ(some[1][static_cast<std::size_t>(d)], all[3][static_cast<std::size_t>(d)]);
  }
  EXPECT_EQ(some[0], some[2]);
}

TEST(Fpfh, PointsWithoutNeighboursOrNormalGetZeroHistograms) {
  Cloud c = plane_patch(0.0, 9);
  c.emplace_back(1.0, 1.0, 1.0);  // isolated
  auto normals = estimate_normals(c, kNormalRadius, {Vec3(0, 0, 1)});
  normals[0] = Eigen::Vector3d::Zero();  // a point without a valid normal
  const auto f = compute_fpfh(c, normals, kFeatureRadius, {static_cast<int>(c.size()) - 1, 0, 400});
  for (float v : f[0]) EXPECT_EQ(v, 0.0f);
  for (float v : f[1]) EXPECT_EQ(v, 0.0f);
  float sum = 0.0f;
  for (float v : f[2]) sum += v;
  EXPECT_NEAR(sum, 300.0f, 1.0f);
}

TEST(Fpfh, BadArgumentsThrow) {
  const Cloud c = plane_patch(0.0, 10);
  const auto normals = estimate_normals(c, kNormalRadius, {Vec3(0, 0, 1)});
  EXPECT_THROW((void)compute_fpfh(c, {normals.begin(), normals.end() - 1}, kFeatureRadius),
               std::invalid_argument);
  EXPECT_THROW((void)compute_fpfh(c, normals, kFeatureRadius, {static_cast<int>(c.size())}),
               std::invalid_argument);
  EXPECT_THROW((void)compute_fpfh(c, normals, kFeatureRadius, {-1}), std::invalid_argument);
  EXPECT_TRUE(compute_fpfh(Cloud{}, {}, kFeatureRadius).empty());
}

TEST(Fpfh, FeatureDistance) {
  Fpfh a{}, b{};
  a[0] = 3.0f;
  b[32] = 4.0f;
  EXPECT_DOUBLE_EQ(feature_distance(a, b), 5.0);
  EXPECT_DOUBLE_EQ(feature_distance(a, a), 0.0);
}

}  // namespace
}  // namespace haptoscope::features
