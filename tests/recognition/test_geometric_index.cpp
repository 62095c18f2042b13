// The geometric candidates' index (core/recognition/geometric_triples.hpp) against brute force: the
// fast acos within its bound, the group test never skipping a group that holds a point the exact tests
// accept, the pair signatures never rejecting a first candidate that has a second, and the shared
// index kept per database content.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "core/recognition/geometric_triples.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Vec3;

TEST(GeometricIndex, FastAcosIsWithinItsBoundOnTheWholeRange) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = -1.0 + 2.0 * i / 200000.0;
    worst = std::max(worst, std::abs(fast_acos(x) - std::acos(x)));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(fast_acos(1.5), 0.0, 1e-12);  // clamped
  EXPECT_NEAR(fast_acos(-1.5), std::numbers::pi, 1e-4);
}

// The exact tests of a pair (q, m) -> (p, n), as GeometricTripleSampler applies them.
bool exact_pair(const Vec3& q, const Eigen::Vector3d& m, const Vec3& p, const Eigen::Vector3d& n, double lo,
                double hi, const std::array<double, 3>& target, double tol) {
  const double d = (p - q).norm();
  return d >= lo && d <= hi && pair_angles_match(pair_angles(q, m, p, n), target, tol);
}

TEST(GeometricIndex, GroupTestKeepsEveryPointTheExactTestsAccept) {
  const database::Database& db = test_support::small_database();
  const GeometricIndex index(db);
  Rng rng(11);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  long accepted = 0, visited = 0, in_band = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int object = trial % static_cast<int>(db.objects.size());
    const auto& mdl = db.objects[static_cast<std::size_t>(object)].model;
    const std::size_t n_pts = mdl.coarse_points.size();
    const std::size_t a = (trial * 7919u) % n_pts, b = (trial * 104729u + 13u) % n_pts;
    if (a == b) continue;
    const Vec3& q = mdl.coarse_points[a];
    const Eigen::Vector3d& m = mdl.coarse_normals[a];
    const double tol = trial % 2 == 0 ? 0.35 : 0.1, dtol = 0.005;
    // A target near an actual pair of the object (so that some points match), perturbed.
    std::array<double, 3> target = pair_angles(q, m, mdl.coarse_points[b], mdl.coarse_normals[b]);
    for (double& t : target) t = std::clamp(t + 0.5 * tol * jitter(rng), 0.0, std::numbers::pi);
    const double d = (mdl.coarse_points[b] - q).norm() + 0.5 * dtol * jitter(rng);
    const double lo = d - dtol, hi = d + dtol;
    std::set<int> seen;
    index.for_each_near_band(
        object, q, lo, hi, [&](const PointGroup& g) { return group_may_match(g, q, m, lo, hi, target, tol); },
        [&](int j, const Vec3& pj, const Eigen::Vector3d&) {
          seen.insert(j);
          const double dj = (pj - q).norm();
          visited += dj >= lo && dj <= hi ? 1 : 0;
        });
    for (std::size_t j = 0; j < n_pts; ++j) {
      if (!(mdl.coarse_normals[j].squaredNorm() > 0.5)) continue;
      const double dj = (mdl.coarse_points[j] - q).norm();
      in_band += dj >= lo && dj <= hi ? 1 : 0;
      if (!exact_pair(q, m, mdl.coarse_points[j], mdl.coarse_normals[j], lo, hi, target, tol)) continue;
      ++accepted;
      EXPECT_EQ(seen.count(static_cast<int>(j)), 1u) << "trial " << trial << " point " << j;
    }
  }
  EXPECT_GT(accepted, 100);     // the trials exercise matches
  EXPECT_LT(visited, in_band);  // and the groups skip points of the distance band
}

TEST(GeometricIndex, SignatureNeverRejectsAFirstCandidateThatHasASecond) {
  const database::Database& db = test_support::small_database();
  const GeometricIndex index(db);
  Rng rng(5);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi), dist(0.0, 0.12);
  int with_pair = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int object = trial % static_cast<int>(db.objects.size());
    const auto& mdl = db.objects[static_cast<std::size_t>(object)].model;
    const int i = static_cast<int>((trial * 31u) % mdl.coarse_points.size());
    const double tol = 0.35, dtol = 0.005;
    const double beta = angle(rng), alpha = angle(rng), d = dist(rng);
    // Brute force: some other point at |d| +- dtol with angle(n_i, u) and angle(n_i, n_j) within tol.
    bool exists = false;
    for (std::size_t j = 0; j < mdl.coarse_points.size() && !exists; ++j) {
      if (static_cast<int>(j) == i || !(mdl.coarse_normals[j].squaredNorm() > 0.5)) continue;
      const auto a = pair_angles(mdl.coarse_points[i], mdl.coarse_normals[i], mdl.coarse_points[j],
                                 mdl.coarse_normals[j]);
      exists = std::abs((mdl.coarse_points[j] - mdl.coarse_points[i]).norm() - d) <= dtol &&
               std::abs(a[0] - alpha) <= tol && std::abs(a[1] - beta) <= tol;
    }
    const bool may =
        index.may_have_pair(object, i, d - dtol, d + dtol, GeometricIndex::angle_mask(beta, alpha, tol));
    if (exists) {
      ++with_pair;
      EXPECT_TRUE(may) << "trial " << trial << ": object " << object << " point " << i;
    }
    rejected += may ? 0 : 1;
  }
  EXPECT_GT(with_pair, 100);
  EXPECT_GT(rejected, 100);  // the signature does reject
}

TEST(GeometricIndex, AngleMaskCoversTheCosineRangeOfTheTolerance) {
  // beta = alpha = pi / 2, tol 0.35: cosines in [cos(1.92), cos(1.22)] = [-0.343, 0.343], bins 2..5 of 8.
  const std::uint64_t mask = GeometricIndex::angle_mask(std::numbers::pi / 2, std::numbers::pi / 2, 0.35);
  for (int b = 0; b < GeometricIndex::kCosBins; ++b)
    for (int a = 0; a < GeometricIndex::kCosBins; ++a) {
      const bool set = ((mask >> (b * GeometricIndex::kCosBins + a)) & 1u) != 0;
      EXPECT_EQ(set, b >= 2 && b <= 5 && a >= 2 && a <= 5) << b << " " << a;
    }
  // At the ends of [0, pi] the range reaches the last bin.
  const std::uint64_t end = GeometricIndex::angle_mask(0.0, std::numbers::pi, 0.1);
  EXPECT_NE(end & (std::uint64_t{1} << ((GeometricIndex::kCosBins - 1) * GeometricIndex::kCosBins + 0)), 0u);
}

TEST(GeometricIndex, SharedIndexIsKeptForTheSameDatabaseContent) {
  const database::Database& db = test_support::small_database();
  const auto a = shared_geometric_index(db), b = shared_geometric_index(db);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(a->firsts().size(), geometric_first_candidates(db).size());
}

}  // namespace
}  // namespace haptoscope::recognition
