// Triplet registration candidates (METHOD.md §4 step 3): the per-object buckets of the pruned sets and
// the sampler of same-object, distance-consistent candidate triples, against a brute-force enumeration
// of every combination of the three raw pruned sets.

#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "core/recognition/candidate_triples.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using features::FeatureMatch;
using geometry::Vec3;
using Key = std::tuple<int, int, int, int>;  // object, p0, p1, p2

// Random pruned sets over the small database's objects (each set `n` matches of random objects and
// coarse points; repeats allowed, as W nearest features can name one object many times).
std::array<std::vector<FeatureMatch>, 3> random_pruned(const database::Database& db, int n,
                                                       std::uint64_t seed, int only_object_in_set2 = -1) {
  Rng rng(seed);
  std::array<std::vector<FeatureMatch>, 3> pruned;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < n; ++i) {
      int obj = std::uniform_int_distribution<int>(0, static_cast<int>(db.objects.size()) - 1)(rng);
      if (k == 2 && only_object_in_set2 >= 0) obj = only_object_in_set2;
      const int pts = static_cast<int>(db.objects[static_cast<std::size_t>(obj)].model.coarse_points.size());
      FeatureMatch m;
      m.ref = {obj, std::uniform_int_distribution<int>(0, pts - 1)(rng)};
      pruned[k].push_back(m);
    }
  return pruned;
}

// Every (c0, c1, c2) of the raw sets of one object whose pairwise distances match the input's.
std::set<Key> brute_force(const database::Database& db,
                          const std::array<std::vector<FeatureMatch>, 3>& pruned,
                          const std::array<Vec3, 3>& p, double tol) {
  std::set<Key> out;
  const double d01 = (p[0] - p[1]).norm(), d02 = (p[0] - p[2]).norm(), d12 = (p[1] - p[2]).norm();
  for (const FeatureMatch& a : pruned[0])
    for (const FeatureMatch& b : pruned[1])
      for (const FeatureMatch& c : pruned[2]) {
        if (a.ref.object != b.ref.object || a.ref.object != c.ref.object) continue;
        const geometry::Cloud& q = db.objects[static_cast<std::size_t>(a.ref.object)].model.coarse_points;
        const Vec3 &qa = q[a.ref.point], &qb = q[b.ref.point], &qc = q[c.ref.point];
        if (std::abs((qa - qb).norm() - d01) <= tol && std::abs((qa - qc).norm() - d02) <= tol &&
            std::abs((qb - qc).norm() - d12) <= tol)
          out.insert({a.ref.object, a.ref.point, b.ref.point, c.ref.point});
      }
  return out;
}

TEST(CandidateTriples, BucketsHoldEachSetsCandidatesByObjectAndFirstsNeedAllThreeSets) {
  const database::Database& db = test_support::small_database();
  const auto pruned = random_pruned(db, 200, 5, /*only_object_in_set2=*/1);
  const PrunedCandidates c = bucket_candidates(pruned, static_cast<int>(db.objects.size()));
  for (int k = 0; k < 3; ++k) {
    std::size_t total = 0;
    for (std::size_t o = 0; o < db.objects.size(); ++o) {
      std::vector<int> expected;
      for (const FeatureMatch& m : pruned[k])
        if (m.ref.object == static_cast<int>(o)) expected.push_back(m.ref.point);
      EXPECT_EQ(c.points[k][o], expected) << "set " << k << " object " << o;
      total += c.points[k][o].size();
    }
    EXPECT_EQ(total, pruned[k].size());
  }
  // Set 2 holds object 1 only: only set 0's candidates of object 1 can start a triple.
  std::vector<features::FeatureRef> expected_firsts;
  for (const FeatureMatch& m : pruned[0])
    if (m.ref.object == 1) expected_firsts.push_back(m.ref);
  ASSERT_EQ(c.firsts.size(), expected_firsts.size());
  ASSERT_FALSE(c.firsts.empty());
  for (std::size_t i = 0; i < c.firsts.size(); ++i) {
    EXPECT_EQ(c.firsts[i].object, 1);
    EXPECT_EQ(c.firsts[i].point, expected_firsts[i].point);
  }
}

TEST(CandidateTriples, SamplesOnlySameObjectDistanceConsistentTriplesAndReachesAllOfThem) {
  const database::Database& db = test_support::small_database();
  const double tol = 0.005;
  int checked_cases = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto pruned = random_pruned(db, 60, seed);
    // The input triplet: three coarse points of object 0 (so consistent triples exist).
    const geometry::Cloud& q0 = db.objects[0].model.coarse_points;
    const std::array<Vec3, 3> p{q0[seed * 7 % q0.size()] + Vec3(0.3, 0, 0),
                                q0[seed * 31 % q0.size()] + Vec3(0.3, 0, 0),
                                q0[seed * 101 % q0.size()] + Vec3(0.3, 0, 0)};
    const std::set<Key> all = brute_force(db, pruned, p, tol);
    const PrunedCandidates c = bucket_candidates(pruned, static_cast<int>(db.objects.size()));
    TripleSampler sampler(c, db, p, tol);
    Rng rng(seed);
    std::set<Key> seen;
    int draws = 0;
    for (int i = 0; i < 20000; ++i) {
      int attempts = 32;
      const std::optional<CandidateTriple> t = sampler.sample(rng, attempts);
      if (!t) continue;  // 32 first candidates without consistent partners
      ++draws;
      const Key key{t->object, t->points[0], t->points[1], t->points[2]};
      ASSERT_TRUE(all.count(key) == 1) << "seed " << seed << ": a triple outside the brute-force set";
      seen.insert(key);
    }
    if (all.empty()) {
      EXPECT_EQ(draws, 0) << "seed " << seed;
      continue;
    }
    ++checked_cases;
    // Every consistent triple has a positive probability: 20000 draws reach all of a few hundred.
    EXPECT_EQ(seen.size(), all.size()) << "seed " << seed;
  }
  EXPECT_GT(checked_cases, 0);
}

TEST(CandidateTriples, NoFirstCandidateOrNoAttemptLeftGivesNothing) {
  const database::Database& db = test_support::small_database();
  std::array<std::vector<FeatureMatch>, 3> pruned;
  FeatureMatch a;
  a.ref = {0, 0};
  FeatureMatch b;
  b.ref = {1, 0};
  pruned[0] = {a};
  pruned[1] = {b};  // another object: no same-object triple can start
  pruned[2] = {a};
  const PrunedCandidates c = bucket_candidates(pruned, static_cast<int>(db.objects.size()));
  EXPECT_TRUE(c.firsts.empty());
  const std::array<Vec3, 3> p{Vec3(0, 0, 0), Vec3(0.03, 0, 0), Vec3(0, 0.03, 0)};
  TripleSampler sampler(c, db, p, 0.005);
  Rng rng(1);
  int attempts = 32;
  EXPECT_FALSE(sampler.sample(rng, attempts).has_value());
  int none = 0;
  EXPECT_FALSE(sampler.sample(rng, none).has_value());
}

}  // namespace
}  // namespace haptoscope::recognition
