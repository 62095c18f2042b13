// FeatureIndex vs a brute-force top-w in double precision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

#include "core/features/feature_index.hpp"

namespace haptoscope::features {
namespace {

// FPFH-like: three 11-bin sub-histograms that each sum to 100.
Fpfh random_histogram(std::mt19937& rng) {
  std::gamma_distribution<float> g(0.5f, 1.0f);
  Fpfh f{};
  for (int s = 0; s < 3; ++s) {
    float sum = 0.0f;
    for (int b = 0; b < 11; ++b) sum += f[static_cast<std::size_t>(s * 11 + b)] = g(rng) + 1e-3f;
    for (int b = 0; b < 11; ++b) f[static_cast<std::size_t>(s * 11 + b)] *= 100.0f / sum;
  }
  return f;
}

struct Ref {
  double distance;
  std::size_t index;
};

std::vector<Ref> brute_top(const std::vector<Fpfh>& features, const Fpfh& q) {
  std::vector<Ref> all(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) all[i] = {feature_distance(features[i], q), i};
  std::sort(all.begin(), all.end(), [](const Ref& a, const Ref& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
  });
  return all;
}

class FeatureIndexVsBruteForce : public ::testing::TestWithParam<std::pair<int, int>> {};  // (n, w)

TEST_P(FeatureIndexVsBruteForce, SameNeighboursModuloTies) {
  const auto [n, w] = GetParam();
  std::mt19937 rng(static_cast<std::uint32_t>(n + w));
  std::vector<Fpfh> features(static_cast<std::size_t>(n));
  std::vector<FeatureRef> refs(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    features[static_cast<std::size_t>(i)] = random_histogram(rng);
    refs[static_cast<std::size_t>(i)] = {i % 45, i / 45};
  }
  const FeatureIndex index(features, refs);
  ASSERT_EQ(index.size(), static_cast<std::size_t>(n));
  for (int q = 0; q < 20; ++q) {
    // Half the queries are database features themselves (distance 0 at rank 0).
    const Fpfh query = q % 2 ? features[static_cast<std::size_t>(q * 7 % n)] : random_histogram(rng);
    const std::vector<Ref> ref = brute_top(features, query);
    const std::vector<FeatureMatch> got = index.nearest(query, w);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(w), ref.size());
    ASSERT_EQ(got.size(), k);
    // Float vs double: distances agree to ~1e-5 relative; a differing ref must be a (near-)tie with the
    // brute-force neighbour of the same rank, and the returned set must be unique.
    const double tol = 1e-4 * std::max(1.0, ref[k - 1].distance);
    std::set<std::pair<int, int>> seen;
    int swapped = 0;
    for (std::size_t i = 0; i < k; ++i) {
      EXPECT_NEAR(got[i].distance, ref[i].distance, tol) << "rank " << i;
      if (i > 0) {
        EXPECT_LE(got[i - 1].distance, got[i].distance);
      }
      EXPECT_TRUE(seen.insert({got[i].ref.object, got[i].ref.point}).second) << "duplicate at rank " << i;
      const FeatureRef& want = refs[ref[i].index];
      if (got[i].ref.object != want.object || got[i].ref.point != want.point) {
        ++swapped;
        const std::size_t gi = static_cast<std::size_t>(got[i].ref.point * 45 + got[i].ref.object);
        EXPECT_NEAR(feature_distance(features[gi], query), ref[i].distance, tol) << "rank " << i;
      }
    }
    // As a set: a returned feature outside the exact top-k must tie (within tol) with the k-th distance.
    std::set<std::pair<int, int>> exact;
    for (std::size_t i = 0; i < k; ++i) exact.insert({refs[ref[i].index].object, refs[ref[i].index].point});
    for (const FeatureMatch& m : got) {
      if (!exact.count({m.ref.object, m.ref.point})) {
        EXPECT_NEAR(m.distance, ref[k - 1].distance, tol);
      }
    }
    RecordProperty("swapped_ranks_last_query", swapped);
    if (q % 2) {
      EXPECT_EQ(got[0].distance, 0.0f);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, FeatureIndexVsBruteForce,
                         ::testing::Values(std::pair{1, 1}, std::pair{63, 5}, std::pair{64, 64},
                                           std::pair{65, 100}, std::pair{5000, 3000}, std::pair{20000, 3000},
                                           std::pair{20000, 1}));

TEST(FeatureIndex, ExactTiesAreOrderedByConstructionOrder) {
  Fpfh a{}, b{};
  b[0] = 1.0f;
  const std::vector<Fpfh> features = {b, a, b, a, b};
  const FeatureIndex index(features, {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}});
  const auto got = index.nearest(a, 5);
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0].ref.object, 0);
  EXPECT_EQ(got[0].ref.point, 1);
  EXPECT_EQ(got[1].ref.object, 1);
  EXPECT_EQ(got[1].ref.point, 1);
  EXPECT_EQ(got[2].ref.object, 0);
  EXPECT_EQ(got[2].ref.point, 0);
  EXPECT_EQ(got[3].ref.object, 1);
  EXPECT_EQ(got[4].ref.object, 2);
  EXPECT_EQ(got[4].distance, 1.0f);
}

TEST(FeatureIndex, EmptyAndDegenerate) {
  const FeatureIndex empty;
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.nearest(Fpfh{}, 10).empty());
  const FeatureIndex two(std::vector<Fpfh>(2), {{0, 0}, {0, 1}});
  EXPECT_TRUE(two.nearest(Fpfh{}, 0).empty());
  EXPECT_TRUE(two.nearest(Fpfh{}, -1).empty());
  EXPECT_EQ(two.nearest(Fpfh{}, 3000).size(), 2u);
  EXPECT_EQ(two.ref(1).point, 1);
  EXPECT_THROW(FeatureIndex(std::vector<Fpfh>(2), {{0, 0}}), std::invalid_argument);
}

TEST(FeatureIndex, MoveKeepsContents) {
  std::mt19937 rng(3);
  std::vector<Fpfh> features(100);
  std::vector<FeatureRef> refs(100);
  for (int i = 0; i < 100; ++i) {
    features[static_cast<std::size_t>(i)] = random_histogram(rng);
    refs[static_cast<std::size_t>(i)] = {0, i};
  }
  FeatureIndex a(features, refs);
  const auto before = a.nearest(features[17], 3);
  FeatureIndex b(std::move(a));
  FeatureIndex c;
  c = std::move(b);
  const auto after = c.nearest(features[17], 3);
  ASSERT_EQ(after.size(), 3u);
  EXPECT_EQ(after[0].ref.point, 17);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(after[i].ref.point, before[i].ref.point);
}

}  // namespace
}  // namespace haptoscope::features
