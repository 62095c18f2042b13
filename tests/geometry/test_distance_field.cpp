// DistanceField vs exact distances (k-d tree and brute force).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/geometry/distance_field.hpp"

namespace haptoscope::geometry {
namespace {

// Points on a sphere of radius 5 cm plus a flat square patch: surfaces with curvature and edges.
Cloud object_cloud(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 3 == 0) {
      c.emplace_back(u(rng), u(rng), -0.07);
    } else {
      c.push_back(0.05 * Vec3(g(rng), g(rng), g(rng)).normalized());
    }
  }
  return c;
}

double brute_distance(const Cloud& cloud, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& c : cloud) best = std::min(best, (c - p).norm());
  return best;
}

Vec3 uniform_in(const Vec3& lo, const Vec3& hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

TEST(DistanceField, InsideWithinInterpolationBound) {
  // Asserted bound: resolution * sqrt(3) / 2 + step / 2. Trilinear interpolation of a 1-Lipschitz
  // function f errs by <= sum_i w_i |v_i - p| <= sqrt(sum_i w_i |v_i - p|^2) <= h sqrt(3) / 2 (per axis
  // the weighted squared offset is t (1 - t) h^2 <= h^2 / 4); rounding the node values adds <= step / 2.
  const Cloud cloud = object_cloud(6000, 1);
  const KdTree tree(cloud);
  const DistanceFieldParams params;  // 2 mm, 3 cm margin, 0.25 m max
  const DistanceField field(tree, params);
  ASSERT_FALSE(field.empty());
  const double bound = field.max_error_inside();
  EXPECT_LT(bound, 0.002 * std::sqrt(3.0) / 2.0 + 0.5 * 0.25 / 65535.0 + 1e-8);

  std::mt19937 rng(2);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 p = uniform_in(field.origin(), field.box_max(), rng);
    ASSERT_TRUE(field.contains(p));
    const double exact = std::min(tree.nearest(p).distance, params.max_distance);
    const double err = std::abs(field.distance(p) - exact);
    worst = std::max(worst, err);
    ASSERT_LE(err, bound) << "at " << p.transpose();
  }
  EXPECT_GT(worst, 1e-5);  // the test does sample off-node points
}

TEST(DistanceField, BoxCoversCloudWithMargin) {
  const Cloud cloud = object_cloud(500, 3);
  const DistanceField field(cloud, DistanceFieldParams{});
  for (const Vec3& p : cloud) {
    EXPECT_TRUE((p.array() - field.origin().array() >= 0.03 - 1e-12).all());
    EXPECT_TRUE((field.box_max().array() - p.array() >= 0.03 - 1e-12).all());
  }
}

TEST(DistanceField, OutsideIsLowerBound) {
  // Outside: value <= exact + bound (a lower bound up to interpolation error) and
  // value >= exact - min(a, b) - bound, where a = distance to the box and b = exact distance at the
  // nearest box point (the true distance is <= a + b, and a + b - sqrt(a^2 + b^2) <= min(a, b)).
  const Cloud cloud = object_cloud(3000, 4);
  const KdTree tree(cloud);
  const DistanceField field(tree, DistanceFieldParams{});
  const double bound = field.max_error_inside();
  const Vec3 lo = field.origin().array() - 0.2, hi = field.box_max().array() + 0.2;
  std::mt19937 rng(5);
  int outside = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 p = uniform_in(lo, hi, rng);
    if (field.contains(p)) continue;
    ++outside;
    const Vec3 q = p.cwiseMax(field.origin()).cwiseMin(field.box_max());
    const double a = (p - q).norm();
    const double b = tree.nearest(q).distance;
    const double exact = tree.nearest(p).distance;
    const double v = field.distance(p);
    ASSERT_LE(v, exact + bound) << "at " << p.transpose();
    ASSERT_GE(v, exact - std::min(a, b) - bound) << "at " << p.transpose();
    ASSERT_GE(v, a);
    ASSERT_GE(v, 0.03 - bound);  // the cloud is at least `margin` inside the box
  }
  EXPECT_GT(outside, 5000);
}

TEST(DistanceField, NodesMatchBruteForceOnTinyCloud) {
  const Cloud cloud = {Vec3(0, 0, 0), Vec3(0.02, 0.01, 0), Vec3(0.01, 0.03, 0.015), Vec3(-0.005, 0.02, 0.01)};
  DistanceFieldParams params;
  params.resolution = 0.004;
  params.margin = 0.01;
  params.max_distance = 0.05;
  const DistanceField field(cloud, params);
  const Eigen::Vector3i d = field.dims();
  ASSERT_EQ(field.values().size(), static_cast<std::size_t>(d.prod()));
  const double half_step = 0.5 * field.quantisation_step() + 1e-12;
  std::size_t i = 0;
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x, ++i) {
        const Vec3 node = field.origin() + params.resolution * Vec3(x, y, z);
        const double exact = std::min(brute_distance(cloud, node), params.max_distance);
        EXPECT_NEAR(field.values()[i] * field.quantisation_step(), exact, half_step);
        EXPECT_NEAR(field.distance(node), exact, half_step + 1e-12);
      }
    }
  }
  // Off-node points against brute force.
  std::mt19937 rng(6);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p = uniform_in(field.origin(), field.box_max(), rng);
    EXPECT_NEAR(field.distance(p), std::min(brute_distance(cloud, p), params.max_distance),
                field.max_error_inside());
  }
}

TEST(DistanceField, ClampsAtMaxDistance) {
  const Cloud cloud = {Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)};
  DistanceFieldParams params;
  params.resolution = 0.005;
  params.max_distance = 0.01;
  const DistanceField field(cloud, params);
  EXPECT_NEAR(field.distance(Vec3(0.05, 0.05, 0.05)), 0.01, 1e-9);
  EXPECT_NEAR(field.distance(Vec3(0, 0, 0)), 0.0, 1e-9);
}

TEST(DistanceField, ThreadCountDoesNotChangeValues) {
  const Cloud cloud = object_cloud(2000, 7);
  DistanceFieldParams one;
  one.threads = 1;
  one.resolution = 0.004;
  DistanceFieldParams three = one;
  three.threads = 3;
  EXPECT_EQ(DistanceField(cloud, one).values(), DistanceField(cloud, three).values());
}

TEST(DistanceField, AssignRoundTrip) {
  const Cloud cloud = object_cloud(1000, 8);
  DistanceFieldParams params;
  params.resolution = 0.004;
  const DistanceField built(cloud, params);
  DistanceField loaded;
  ASSERT_TRUE(loaded.assign(built.params(), built.origin(), built.dims(), built.values()));
  EXPECT_EQ(loaded.values(), built.values());
  EXPECT_EQ(loaded.origin(), built.origin());
  EXPECT_EQ(loaded.dims(), built.dims());
  std::mt19937 rng(9);
  const Vec3 lo = built.origin().array() - 0.05, hi = built.box_max().array() + 0.05;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = uniform_in(lo, hi, rng);
    EXPECT_EQ(loaded.distance(p), built.distance(p));
  }
}

TEST(DistanceField, AssignRejectsInconsistentParts) {
  const DistanceField built(object_cloud(200, 10), DistanceFieldParams{0.01, 0.01, 0.25, 1});
  DistanceField f = built;
  const auto values = built.values();
  Eigen::Vector3i dims = built.dims();
  EXPECT_FALSE(f.assign(built.params(), built.origin(), dims, {values.begin(), values.end() - 1}));
  EXPECT_FALSE(f.assign(built.params(), built.origin(), Eigen::Vector3i(1, dims.y(), dims.z()), values));
  EXPECT_FALSE(f.assign(DistanceFieldParams{0.0, 0.01, 0.25, 1}, built.origin(), dims, values));
  EXPECT_FALSE(f.assign(DistanceFieldParams{0.01, 0.01, -1.0, 1}, built.origin(), dims, values));
  EXPECT_FALSE(f.assign(built.params(), Eigen::Vector3d(std::nan(""), 0, 0), dims, values));
  EXPECT_EQ(f.values(), built.values());  // unchanged after failures
  EXPECT_EQ(f.dims(), built.dims());
}

TEST(DistanceField, EmptyField) {
  const DistanceField none;
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(std::isinf(none.distance(Vec3::Zero())));
  EXPECT_FALSE(none.contains(Vec3::Zero()));
  const DistanceField from_empty(Cloud{}, DistanceFieldParams{});
  EXPECT_TRUE(from_empty.empty());
  const DistanceField bad_params(Cloud{Vec3::Zero()}, DistanceFieldParams{-1.0, 0.01, 0.25, 1});
  EXPECT_TRUE(bad_params.empty());
}

TEST(DistanceField, SinglePointIsExactAlongAxes) {
  DistanceFieldParams params;
  params.resolution = 0.001;
  params.margin = 0.01;
  const DistanceField field(Cloud{Vec3(0.1, 0.2, 0.3)}, params);
  EXPECT_EQ(field.dims(), Eigen::Vector3i(21, 21, 21));
  EXPECT_NEAR(field.distance(Vec3(0.105, 0.2, 0.3)), 0.005, 0.5 * field.quantisation_step() + 1e-12);
  // Outside along an axis the lower bound is exact: sqrt(a^2 + 0) with the nearest box point on the ray...
  // not quite (q is 1 cm away), so check the bound sqrt(a^2 + b^2) = sqrt(0.02^2 + 0.01^2) <= 0.03.
  const double v = field.distance(Vec3(0.13, 0.2, 0.3));
  EXPECT_NEAR(v, std::hypot(0.02, 0.01), 1e-6);
  EXPECT_LE(v, 0.03);
}

}  // namespace
}  // namespace haptoscope::geometry
