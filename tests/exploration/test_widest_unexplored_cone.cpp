// Widest Unexplored Cone against a brute-force search over 200k directions.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/rng.hpp"
#include "core/exploration/widest_unexplored_cone.hpp"

namespace haptoscope::exploration {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d random_unit(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// Best half angle over a dense Fibonacci sphere (spacing ~0.45 deg).
double brute_force_best(const geometry::Cloud& cloud, const Eigen::Vector3d& vertex,
                        Eigen::Vector3d* axis = nullptr) {
  const int n = 200000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  double best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d a(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const double h = empty_cone_half_angle(cloud, vertex, a);
    if (h > best) {
      best = h;
      if (axis) *axis = a;
    }
  }
  return best;
}

void expect_matches_brute_force(const geometry::Cloud& cloud, const Eigen::Vector3d& vertex) {
  const Cone cone = widest_unexplored_cone(cloud, vertex);
  EXPECT_NEAR(cone.axis.norm(), 1.0, 1e-12);
  EXPECT_NEAR(cone.half_angle, empty_cone_half_angle(cloud, vertex, cone.axis), 1e-12);
  const double brute = brute_force_best(cloud, vertex);
  EXPECT_GE(cone.half_angle, brute - 0.5 * kDeg)
      << "wuc " << cone.half_angle / kDeg << " deg, brute " << brute / kDeg;
}

TEST(WidestUnexploredCone, HemisphereCapPointsToEmptySide) {
  Rng rng(1);
  geometry::Cloud cloud;
  const Eigen::Vector3d centre(0.3, -0.1, 0.5);
  for (int i = 0; i < 400; ++i) {
    Eigen::Vector3d u = random_unit(rng);
    if (u.dot(Eigen::Vector3d(1, 1, 0).normalized()) < 0.0) u = -u;  // cap around +(x+y)
    cloud.push_back(centre + 0.05 * u);
  }
  const Cone cone = widest_unexplored_cone(cloud, centre);
  EXPECT_GT(-cone.axis.dot(Eigen::Vector3d(1, 1, 0).normalized()), 0.98);
  EXPECT_GT(cone.half_angle, 80 * kDeg);
  expect_matches_brute_force(cloud, centre);
}

TEST(WidestUnexploredCone, RandomClusters) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    Rng rng(100 + seed);
    geometry::Cloud cloud;
    for (int c = 0; c < 6; ++c) {
      const Eigen::Vector3d centre = random_unit(rng);
      for (int i = 0; i < 50; ++i) cloud.push_back(0.1 * (centre + 0.15 * random_unit(rng)));
    }
    expect_matches_brute_force(cloud, Eigen::Vector3d::Zero());
  }
}

TEST(WidestUnexploredCone, CubeWithOneEmptyFace) {
  Rng rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  geometry::Cloud cloud;
  for (int face = 0; face < 6; ++face) {
    if (face == 4) continue;  // face +y (axis 1, positive side) left unexplored
    const int axis = face % 3;
    const double side = face < 3 ? -0.05 : 0.05;
    for (int i = 0; i < 100; ++i) {
      Eigen::Vector3d p(u(rng), u(rng), u(rng));
      p[axis] = side;
      cloud.push_back(p);
    }
  }
  const Cone cone = widest_unexplored_cone(cloud, Eigen::Vector3d::Zero());
  EXPECT_GT(cone.axis.y(), 0.95);
  EXPECT_GT(cone.half_angle, 45 * kDeg);  // at least up to the empty face's edges
  EXPECT_LT(cone.half_angle, 55 * kDeg);
  expect_matches_brute_force(cloud, Eigen::Vector3d::Zero());
}

TEST(WidestUnexploredCone, EdgeCases) {
  const Eigen::Vector3d v(0.1, 0.2, 0.3);
  const Cone empty = widest_unexplored_cone({}, v);
  EXPECT_NEAR(empty.half_angle, M_PI, 1e-12);
  EXPECT_NEAR(empty.axis.norm(), 1.0, 1e-12);
  const Cone coincident = widest_unexplored_cone({v, v, v}, v);
  EXPECT_NEAR(coincident.half_angle, M_PI, 1e-12);
  const Cone single = widest_unexplored_cone({v + Eigen::Vector3d(0, 0, 0.1)}, v);
  EXPECT_LT((single.axis - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(single.half_angle, M_PI, 1e-12);
  // Two antipodal points: any direction on the equator, 90 degrees.
  const Cone two =
      widest_unexplored_cone({v + Eigen::Vector3d(0, 0, 0.1), v - Eigen::Vector3d(0, 0, 0.1)}, v);
  EXPECT_NEAR(two.half_angle, M_PI / 2, 1e-6);
  EXPECT_NEAR(two.axis.z(), 0.0, 1e-6);
}

TEST(WidestUnexploredCone, Deterministic) {
  Rng rng(9);
  geometry::Cloud cloud;
  for (int i = 0; i < 300; ++i) cloud.push_back(random_unit(rng) + Eigen::Vector3d(0.2 * i / 300.0, 0, 0));
  const Cone a = widest_unexplored_cone(cloud, Eigen::Vector3d::Zero());
  const Cone b = widest_unexplored_cone(cloud, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.axis, b.axis);
  EXPECT_EQ(a.half_angle, b.half_angle);
}

TEST(WidestUnexploredCone, WristTargetOnBoundingSphere) {
  Cone cone;
  cone.axis = Eigen::Vector3d(0, 1, 1).normalized();
  const Eigen::Vector3d vertex(0.5, 0, 0.2);
  const WristTarget t = wuc_wrist_target(cone, vertex, 0.1);
  EXPECT_NEAR((t.position - vertex).norm(), 0.2, 1e-12);
  EXPECT_LT((t.position - vertex - 0.2 * cone.axis).norm(), 1e-12);
  EXPECT_LT((t.approach + cone.axis).norm(), 1e-12);
  EXPECT_LT((t.T_world_eef.linear().col(2) - t.approach).norm(), 1e-12);
  EXPECT_LT((t.T_world_eef.translation() - t.position).norm(), 1e-12);
}

}  // namespace
}  // namespace haptoscope::exploration
