// Registration candidates by geometry (core/recognition/geometric_triples.hpp): the point-pair angles
// on hand-computed cases, the sampler against a brute-force enumeration of every consistent triple,
// and Batch RANSAC with every registration geometric (no feature pruning) on a noiseless input.

#include <gtest/gtest.h>

#include <numbers>
#include <set>
#include <tuple>

#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/geometric_triples.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;
using Key = std::tuple<int, int, int, int>;  // object, p0, p1, p2
constexpr double kPi = std::numbers::pi;

TEST(GeometricTriples, PairAnglesOnHandComputedCases) {
  // n_a = z, n_b = x, u = x: angle(n_a, n_b) = 90, angle(n_a, u) = 90, angle(n_b, u) = 0.
  const auto a = pair_angles({0, 0, 0}, Eigen::Vector3d::UnitZ(), {0.02, 0, 0}, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(a[0], kPi / 2, 1e-12);
  EXPECT_NEAR(a[1], kPi / 2, 1e-12);
  EXPECT_NEAR(a[2], 0.0, 1e-12);
  // n_a at 45 deg in x-z, n_b = -z, u = -z: 135, 135, 0.
  const Eigen::Vector3d n45 = Eigen::Vector3d(1, 0, 1).normalized();
  const auto b = pair_angles({0, 0, 0}, n45, {0, 0, -0.03}, -Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(b[0], 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(b[1], 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(b[2], 0.0, 1e-12);
  EXPECT_TRUE(pair_angles_match({0.1, 0.2, 0.3}, {0.2, 0.1, 0.39}, 0.1));
  EXPECT_FALSE(pair_angles_match({0.1, 0.2, 0.3}, {0.1, 0.2, 0.41}, 0.1));
}

TEST(GeometricTriples, FirstCandidatesAreEveryCoarsePointWithANormal) {
  const database::Database& db = test_support::small_database();
  const std::vector<CoarseRef> firsts = geometric_first_candidates(db);
  std::size_t expected = 0;
  for (const auto& o : db.objects)
    for (const Eigen::Vector3d& n : o.model.coarse_normals) expected += n.squaredNorm() > 0.5 ? 1 : 0;
  ASSERT_GT(expected, 0u);
  EXPECT_EQ(firsts.size(), expected);
  for (std::size_t i = 1; i < firsts.size(); ++i)  // object order, then point order
    EXPECT_TRUE(std::pair(firsts[i - 1].object, firsts[i - 1].point) <
                std::pair(firsts[i].object, firsts[i].point));
}

TEST(GeometricTriples, IndexVisitsEveryPointInTheDistanceBandAndFewOthers) {
  const database::Database& db = test_support::small_database();
  const GeometricIndex index(db);
  Rng rng(3);
  std::uniform_real_distribution<double> u(-0.08, 0.08), d(0.0, 0.12);
  std::size_t visited = 0, total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int object = trial % static_cast<int>(db.objects.size());
    const auto& m = db.objects[static_cast<std::size_t>(object)].model;
    const Vec3 q(u(rng), u(rng), u(rng));
    const double lo = d(rng) - 0.01, hi = lo + 0.01;  // lo < 0 in some trials: a ball
    std::set<int> seen;
    index.for_each_near_band(object, q, lo, hi, [&](int j, const Vec3& pj, const Eigen::Vector3d& nj) {
      EXPECT_TRUE(seen.insert(j).second) << "twice";
      EXPECT_EQ(pj, m.coarse_points[static_cast<std::size_t>(j)]);
      EXPECT_EQ(nj, m.coarse_normals[static_cast<std::size_t>(j)]);
    });
    for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
      const double dist = (m.coarse_points[j] - q).norm();
      if (dist >= lo && dist <= hi && m.coarse_normals[j].squaredNorm() > 0.5) {
        EXPECT_EQ(seen.count(static_cast<int>(j)), 1u) << "trial " << trial << " point " << j;
      }
    }
    visited += seen.size();
    total += m.coarse_points.size();
  }
  EXPECT_LT(visited, total / 2);  // the cells skip most of an object
}

// Every (first, c1, c2) of `firsts`' objects that passes the distance and angle tests, by enumeration.
std::set<Key> brute_force(const database::Database& db, const std::vector<CoarseRef>& firsts,
                          const std::array<Vec3, 3>& p, const std::array<Eigen::Vector3d, 3>& n, double tol,
                          double ntol) {
  std::set<Key> out;
  const auto pair_ok = [&](const Vec3& qa, const Eigen::Vector3d& ma, const Vec3& qb,
                           const Eigen::Vector3d& mb, int ia, int ib) {
    if (std::abs((qa - qb).norm() - (p[ia] - p[ib]).norm()) > tol) return false;
    const auto x = pair_angles(qa, ma, qb, mb), y = pair_angles(p[ia], n[ia], p[ib], n[ib]);
    for (int k = 0; k < 3; ++k)
      if (std::abs(x[k] - y[k]) > ntol) return false;
    return true;
  };
  for (const CoarseRef& f : firsts) {
    const auto& m = db.objects[static_cast<std::size_t>(f.object)].model;
    const Vec3& q0 = m.coarse_points[f.point];
    const Eigen::Vector3d& m0 = m.coarse_normals[f.point];
    for (std::size_t b = 0; b < m.coarse_points.size(); ++b) {
      if (!pair_ok(q0, m0, m.coarse_points[b], m.coarse_normals[b], 0, 1)) continue;
      for (std::size_t c = 0; c < m.coarse_points.size(); ++c)
        if (pair_ok(q0, m0, m.coarse_points[c], m.coarse_normals[c], 0, 2) &&
            pair_ok(m.coarse_points[b], m.coarse_normals[b], m.coarse_points[c], m.coarse_normals[c], 1, 2))
          out.insert({f.object, f.point, static_cast<int>(b), static_cast<int>(c)});
    }
  }
  return out;
}

TEST(GeometricTriples, SamplesOnlyConsistentTriplesAndReachesAllOfThemIncludingTheTrueOne) {
  const database::Database& db = test_support::small_database();
  const double tol = 0.003, ntol = 0.15;
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    // The input: three coarse points of the blocks (object 0) with their normals, at a random pose.
    const auto& m = db.objects[0].model;
    const std::size_t n_pts = m.coarse_points.size();
    const std::array<int, 3> idx{static_cast<int>(seed * 7 % n_pts), static_cast<int>(seed * 131 % n_pts),
                                 static_cast<int>(seed * 257 % n_pts)};
    const Pose T = test_support::random_pose(seed);
    std::array<Vec3, 3> p;
    std::array<Eigen::Vector3d, 3> n;
    for (int k = 0; k < 3; ++k) {
      p[k] = T * m.coarse_points[idx[k]];
      n[k] = T.linear() * m.coarse_normals[idx[k]];
    }
    if ((p[0] - p[1]).norm() < 0.01 || (p[0] - p[2]).norm() < 0.01 || (p[1] - p[2]).norm() < 0.01) continue;
    // A few first candidates of every object, among them the true one.
    std::vector<CoarseRef> firsts{{0, idx[0]}};
    for (int o = 0; o < static_cast<int>(db.objects.size()); ++o)
      for (int k = 0; k < 2; ++k)
        firsts.push_back(
            {o, static_cast<int>((seed * 53 + 97 * k) % db.objects[o].model.coarse_points.size())});
    const std::set<Key> all = brute_force(db, firsts, p, n, tol, ntol);
    ASSERT_EQ(all.count({0, idx[0], idx[1], idx[2]}), 1u) << "seed " << seed << ": the true triple passes";
    const GeometricIndex index(db, firsts);
    GeometricTripleSampler sampler(index, db, p, n, tol, ntol);
    Rng rng(seed);
    std::set<Key> seen;
    for (int i = 0; i < 5000; ++i) {
      int attempts = 32;
      const std::optional<CandidateTriple> t = sampler.sample(rng, attempts);
      if (!t) continue;
      const Key key{t->object, t->points[0], t->points[1], t->points[2]};
      ASSERT_EQ(all.count(key), 1u) << "seed " << seed << ": a triple outside the brute-force set";
      seen.insert(key);
    }
    EXPECT_EQ(seen.size(), all.size()) << "seed " << seed << " (" << all.size() << " consistent triples)";
    ++checked;
  }
  EXPECT_GT(checked, 1);
}

TEST(GeometricTriples, NoFirstCandidateOrNoAttemptLeftGivesNothing) {
  const database::Database& db = test_support::small_database();
  const std::vector<CoarseRef> none_first;
  const std::array<Vec3, 3> p{Vec3(0, 0, 0), Vec3(0.03, 0, 0), Vec3(0, 0.03, 0)};
  const std::array<Eigen::Vector3d, 3> n{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
                                         Eigen::Vector3d::UnitZ()};
  const GeometricIndex no_index(db, none_first);
  GeometricTripleSampler empty(no_index, db, p, n, 0.005, 0.35);
  Rng rng(1);
  int attempts = 32;
  EXPECT_FALSE(empty.sample(rng, attempts).has_value());
  const GeometricIndex index(db);
  GeometricTripleSampler sampler(index, db, p, n, 0.005, 0.35);
  int zero = 0;
  EXPECT_FALSE(sampler.sample(rng, zero).has_value());
}

// Every registration geometric (G = R): no FPFH is computed or pruned; the blocks are found and a
// coarse pose is among the best, as the FPFH-pruned search gives on this input (test_batch_ransac).
TEST(GeometricTriples, BatchRansacWithEveryRegistrationGeometricFindsTheBlocks) {
  const database::Database& db = test_support::small_database();
  const int blocks = test_support::index_of(db, "blocks");
  const Cloud& model = db.objects[static_cast<std::size_t>(blocks)].model.coarse_points;
  const std::vector<Eigen::Vector3d>& model_n =
      db.objects[static_cast<std::size_t>(blocks)].model.coarse_normals;
  for (const std::uint64_t seed : {3u, 4u}) {
    const Pose truth = test_support::random_pose(seed);
    const Cloud input = test_support::transformed(model, truth);
    std::vector<Eigen::Vector3d> normals;
    for (const Eigen::Vector3d& v : model_n) normals.push_back(truth.linear() * v);
    const Cloud free;
    RecognitionParams params = test_support::fast_params();
    params.geometric_registrations = params.registrations_per_triplet;
    BatchRansacInput in{input, free};
    in.normals = &normals;
    BatchRansacStats stats;
    const auto hyps = batch_ransac(in, db, params, seed, nullptr, &stats);
    ASSERT_FALSE(hyps.empty()) << stats.message;
    EXPECT_EQ(stats.registrations + stats.failed_registrations, 15 * params.registrations_per_triplet);
    EXPECT_EQ(hyps.front().object, blocks) << "seed " << seed;
    double closest = 1e9;
    for (std::size_t k = 0; k < std::min<std::size_t>(10, hyps.size()); ++k)
      if (hyps[k].object == blocks)
        closest = std::min(closest, test_support::pose_error(model, truth, hyps[k].T_world_object));
    EXPECT_LT(closest, 0.01) << "seed " << seed;
    // Deterministic, and a different stream from the FPFH-pruned registrations (kGeometricPurpose).
    const auto again = batch_ransac(in, db, params, seed);
    ASSERT_EQ(again.size(), hyps.size());
    for (std::size_t k = 0; k < hyps.size(); ++k)
      EXPECT_TRUE(again[k].T_world_object.isApprox(hyps[k].T_world_object));
  }
}

// G = 0 is the thesis search: the same hypotheses whatever pair_normal_tolerance (only G > 0 reads it).
TEST(GeometricTriples, ZeroGeometricRegistrationsIsTheFpfhSearch) {
  const database::Database& db = test_support::small_database();
  const Cloud input =
      test_support::transformed(test_support::object_cloud(db, "mug"), test_support::random_pose(8));
  const Cloud free;
  RecognitionParams a = test_support::fast_params();
  a.geometric_registrations = 0;  // the default is 25
  RecognitionParams b = a;
  b.pair_normal_tolerance = 0.1;
  const auto ha = batch_ransac({input, free}, db, a, 5), hb = batch_ransac({input, free}, db, b, 5);
  ASSERT_EQ(ha.size(), hb.size());
  ASSERT_FALSE(ha.empty());
  for (std::size_t k = 0; k < ha.size(); ++k)
    EXPECT_TRUE(ha[k].T_world_object.isApprox(hb[k].T_world_object));
}

}  // namespace
}  // namespace haptoscope::recognition
