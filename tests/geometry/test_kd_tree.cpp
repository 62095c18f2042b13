// KdTree vs brute force on random clouds (DESIGN.md: a brute-force reference for every accelerated
// structure).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::geometry {
namespace {

Cloud random_cloud(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Cloud c(n);
  for (Vec3& p : c) p = Vec3(u(rng), u(rng), u(rng));
  return c;
}

std::vector<Neighbour> brute_sorted(const Cloud& cloud, const Vec3& q) {
  std::vector<Neighbour> all(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) all[i] = {static_cast<int>(i), (cloud[i] - q).norm()};
  std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
  });
  return all;
}

// Random clouds have no ties (probability 0): indices must match rank by rank, distances to 1e-12.
void expect_same(const std::vector<Neighbour>& got, const std::vector<Neighbour>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].index, want[i].index) << "rank " << i;
    EXPECT_NEAR(got[i].distance, want[i].distance, 1e-12) << "rank " << i;
  }
}

class KdTreeVsBruteForce : public ::testing::TestWithParam<std::size_t> {};

TEST_P(KdTreeVsBruteForce, NearestKNearestAndRadiusMatch) {
  const Cloud cloud = random_cloud(GetParam(), 7u + static_cast<std::uint32_t>(GetParam()));
  const KdTree tree(cloud);
  ASSERT_EQ(tree.size(), cloud.size());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-0.15, 0.15);  // some queries outside the cloud's box
  for (int q = 0; q < 1000; ++q) {
    const Vec3 query(u(rng), u(rng), u(rng));
    const std::vector<Neighbour> ref = brute_sorted(cloud, query);

    const Neighbour n = tree.nearest(query);
    EXPECT_NEAR(n.distance, ref[0].distance, 1e-12);
    EXPECT_NEAR((cloud[static_cast<std::size_t>(n.index)] - query).norm(), ref[0].distance, 1e-12);

    const int k = 1 + q % 17;
    expect_same(
        tree.k_nearest(query, k),
        {ref.begin(), ref.begin() + std::min<std::ptrdiff_t>(k, static_cast<std::ptrdiff_t>(ref.size()))});

    const double radius = 0.005 + 0.03 * (q % 5) / 4.0;
    const auto end =
        std::find_if(ref.begin(), ref.end(), [&](const Neighbour& r) { return r.distance > radius; });
    expect_same(tree.within_radius(query, radius), {ref.begin(), end});
  }
}

INSTANTIATE_TEST_SUITE_P(CloudSizes, KdTreeVsBruteForce, ::testing::Values(1, 13, 1000, 20000));

TEST(KdTree, SeededNearestIsExact) {
  const Cloud cloud = random_cloud(5000, 11);
  const KdTree tree(cloud);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.5, 0.5);  // mostly far from the cloud
  std::uniform_int_distribution<int> any(0, 4999);
  for (int q = 0; q < 1000; ++q) {
    const Vec3 query(u(rng), u(rng), u(rng));
    const Neighbour exact = brute_sorted(cloud, query)[0];
    const Neighbour seeded = tree.nearest(query, any(rng));
    EXPECT_EQ(seeded.index, exact.index);
    EXPECT_NEAR(seeded.distance, exact.distance, 1e-12);
  }
  EXPECT_EQ(tree.nearest(Vec3::Zero(), -1).index,
            tree.nearest(Vec3::Zero()).index);  // bad hint: plain search
  EXPECT_EQ(tree.nearest(Vec3::Zero(), 5000).index, tree.nearest(Vec3::Zero()).index);
  EXPECT_EQ(KdTree().nearest(Vec3::Zero(), 0).index, -1);
}

TEST(KdTree, NearestWithinIsTheExactNearestOrNothing) {
  const Cloud cloud = random_cloud(5000, 13);
  const KdTree tree(cloud);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-0.3, 0.3);  // inside, near and far from the cloud
  std::uniform_int_distribution<int> any(-1, 5999);     // no hint, hints in range, out of range
  int found = 0, none = 0;
  for (int q = 0; q < 2000; ++q) {
    const Vec3 query(u(rng), u(rng), u(rng));
    const double max_distance = 0.03;
    const Neighbour exact = brute_sorted(cloud, query)[0];
    const Neighbour got = tree.nearest_within(query, max_distance, any(rng));
    if (exact.distance <= max_distance) {
      ++found;
      EXPECT_EQ(got.index, exact.index);
      EXPECT_NEAR(got.distance, exact.distance, 1e-12);
    } else {
      ++none;
      EXPECT_EQ(got.index, -1);
      EXPECT_TRUE(std::isinf(got.distance));
    }
  }
  EXPECT_GT(found, 100);  // both branches exercised
  EXPECT_GT(none, 100);
  // A point at exactly the bound is within it.
  const KdTree two(Cloud{Vec3(0, 0, 0), Vec3(0.5, 0, 0)});
  EXPECT_EQ(two.nearest_within(Vec3(0.25, 0, 0.0), 0.25).index >= 0, true);
  EXPECT_EQ(two.nearest_within(Vec3(0.1, 0, 0), 0.05).index, -1);
  EXPECT_EQ(two.nearest_within(Vec3(0.1, 0, 0), 0.2, 1).index, 0);  // a hint beyond the bound is ignored
  EXPECT_EQ(KdTree().nearest_within(Vec3::Zero(), 1.0).index, -1);
  EXPECT_EQ(two.nearest_within(Vec3::Zero(), -1.0).index, -1);
}

TEST(KdTree, EmptyTree) {
  const KdTree tree;
  EXPECT_TRUE(tree.empty());
  const Neighbour n = tree.nearest(Vec3::Zero());
  EXPECT_EQ(n.index, -1);
  EXPECT_TRUE(std::isinf(n.distance));
  EXPECT_TRUE(tree.k_nearest(Vec3::Zero(), 5).empty());
  EXPECT_TRUE(tree.within_radius(Vec3::Zero(), 1.0).empty());
  const KdTree from_empty_cloud(Cloud{});
  EXPECT_EQ(from_empty_cloud.nearest(Vec3::Ones()).index, -1);
}

TEST(KdTree, DegenerateArguments) {
  const KdTree tree(random_cloud(50, 3));
  EXPECT_TRUE(tree.k_nearest(Vec3::Zero(), 0).empty());
  EXPECT_TRUE(tree.k_nearest(Vec3::Zero(), -2).empty());
  EXPECT_EQ(tree.k_nearest(Vec3::Zero(), 500).size(), 50u);  // k > size: all points
  EXPECT_TRUE(tree.within_radius(Vec3::Zero(), -1.0).empty());
}

TEST(KdTree, DuplicatePointsAndExactRadius) {
  const Cloud cloud = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0)};
  const KdTree tree(cloud);
  const auto r = tree.within_radius(Vec3(0, 0, 0), 1.0);  // the two points at exactly 1 are included
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].index, 0);
  EXPECT_EQ(r[1].index, 1);  // ties sorted by index
  EXPECT_EQ(r[2].index, 2);
  const auto k = tree.k_nearest(Vec3(1, 0, 0), 2);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0].distance, 0.0);
  EXPECT_EQ(k[1].distance, 0.0);
}

TEST(KdTree, MoveKeepsPoints) {
  KdTree a(random_cloud(100, 5));
  const Vec3 q(0.01, 0.02, 0.03);
  const Neighbour before = a.nearest(q);
  KdTree b(std::move(a));
  EXPECT_EQ(b.nearest(q).index, before.index);
  KdTree c;
  c = std::move(b);
  EXPECT_EQ(c.nearest(q).index, before.index);
  EXPECT_EQ(c.size(), 100u);
}

}  // namespace
}  // namespace haptoscope::geometry
