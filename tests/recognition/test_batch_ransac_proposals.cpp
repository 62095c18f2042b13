// Batch RANSAC's proposal options (not in the thesis, docs/accuracy.md session 5): the registration
// prescreen (registration_candidates M > R: the R best of M candidate registrations by Eq 5.1 on a
// subsample) and the per-object limit of the returned hypotheses (keep_per_object).

#include <gtest/gtest.h>

#include <map>

#include "core/recognition/batch_ransac.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using test_support::fast_params;
using test_support::random_pose;
using test_support::transformed;

const database::Database& db() { return test_support::small_database(); }

void expect_same(const std::vector<Hypothesis>& a, const std::vector<Hypothesis>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_EQ(a[i].evaluation.log_weight, b[i].evaluation.log_weight);
    EXPECT_TRUE(a[i].T_world_object.matrix() == b[i].T_world_object.matrix());
  }
}

TEST(BatchRansacProposals, CandidatesAtMostRAreTheThesisDraws) {
  const Cloud input = transformed(test_support::object_cloud(db(), "mug"), random_pose(6));
  const Cloud free;
  RecognitionParams p = fast_params();
  const auto thesis = batch_ransac({input, free}, db(), p, 9, nullptr, nullptr, 2);
  p.registration_candidates = p.registrations_per_triplet;  // M = R: no prescreen
  expect_same(thesis, batch_ransac({input, free}, db(), p, 9, nullptr, nullptr, 2));
}

TEST(BatchRansacProposals, PrescreenKeepsRRegistrationsPerTripletAndFindsTheObject) {
  const int blocks = test_support::index_of(db(), "blocks");
  const Cloud& model = db().objects[static_cast<std::size_t>(blocks)].model.fine_points;
  const Cloud free;
  for (const std::uint64_t seed : {11u, 2u}) {
    const geometry::Pose truth = random_pose(seed);
    const Cloud input = transformed(model, truth);
    RecognitionParams p = fast_params();
    p.registration_candidates = 10 * p.registrations_per_triplet;
    BatchRansacStats stats;
    const auto hyps = batch_ransac({input, free}, db(), p, seed, nullptr, &stats, 2);
    EXPECT_EQ(stats.registrations + stats.failed_registrations, 15 * p.registrations_per_triplet);
    ASSERT_FALSE(hyps.empty());
    EXPECT_EQ(hyps.front().object, blocks) << "seed " << seed;
    std::map<int, int> per_triplet;
    for (const Hypothesis& h : hyps) {
      ++per_triplet[h.triplet];
      EXPECT_LT(h.sample, p.registrations_per_triplet);
      EXPECT_EQ(h.id, static_cast<std::int64_t>(h.triplet) * p.registrations_per_triplet + h.sample);
    }
    for (const auto& [t, n] : per_triplet) EXPECT_LE(n, p.registrations_per_triplet) << "triplet " << t;
    // Deterministic and independent of the thread count.
    expect_same(hyps, batch_ransac({input, free}, db(), p, seed, nullptr, nullptr, 1));
  }
}

// The prescreen's R kept registrations fit the input at least as well as R plain draws: the best
// weight of every triplet is no lower (the R best of M >= R draws that begin with the same R draws).
TEST(BatchRansacProposals, PrescreenedTripletsAreNoWorseThanPlainDraws) {
  const Cloud input = transformed(test_support::object_cloud(db(), "blocks"), random_pose(4));
  const Cloud free;
  RecognitionParams p = fast_params();
  p.prescreen_points = 100000;  // the prescreen scores every point: its order is the full evaluation's
  const auto plain = batch_ransac({input, free}, db(), p, 3, nullptr, nullptr, 2);
  p.registration_candidates = 4 * p.registrations_per_triplet;
  const auto screened = batch_ransac({input, free}, db(), p, 3, nullptr, nullptr, 2);
  std::map<int, double> best_plain, best_screened;
  for (const Hypothesis& h : plain)
    if (!best_plain.count(h.triplet)) best_plain[h.triplet] = h.evaluation.log_weight;
  for (const Hypothesis& h : screened)
    if (!best_screened.count(h.triplet)) best_screened[h.triplet] = h.evaluation.log_weight;
  ASSERT_EQ(best_plain.size(), best_screened.size());
  for (const auto& [t, w] : best_plain) EXPECT_GE(best_screened[t], w) << "triplet " << t;
}

TEST(BatchRansacProposals, KeepPerObjectIsTheFullResultLimitedPerObject) {
  const Cloud input = transformed(test_support::object_cloud(db(), "mug"), random_pose(8));
  const Cloud free;
  const RecognitionParams p = fast_params();
  const auto all = batch_ransac({input, free}, db(), p, 5, nullptr, nullptr, 2);
  for (const int k : {1, 3}) {
    std::vector<Hypothesis> expected;
    std::map<int, int> taken;
    for (const Hypothesis& h : all)
      if (++taken[h.object] <= k) expected.push_back(h);
    if (expected.size() > 4) expected.resize(4);
    for (const int threads : {1, 2}) {
      BatchRansacInput in{input, free};
      in.keep = 4;
      in.keep_per_object = k;
      const auto limited = batch_ransac(in, db(), p, 5, nullptr, nullptr, threads);
      expect_same(limited, expected);
    }
  }
}

}  // namespace
}  // namespace haptoscope::recognition
