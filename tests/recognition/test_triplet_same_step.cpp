// Triplets within one exploration step (RecognitionParams::triplet_same_step, docs/accuracy.md
// "Session 7: underwater"): the sampler against a brute-force check of every triplet it returns, the
// groups, and the wiring through Batch RANSAC.

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "core/common/rng.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/triplet_sampling.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Vec3;

// Three steps' patches: step 0 a 5 x 5 grid at 1 cm pitch (holds triplets 2 cm apart), step 1 a
// 3 x 3 grid at 4 mm pitch (spans 1.1 cm: holds none), step 2 a 5 x 5 grid at 1 cm pitch 10 cm away.
struct Patches {
  Cloud cloud;
  std::vector<int> step;
};
Patches three_patches() {
  Patches p;
  const auto grid = [&](int n, double pitch, const Vec3& origin, int step) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        p.cloud.push_back(origin + Vec3(pitch * i, pitch * j, 0.0));
        p.step.push_back(step);
      }
  };
  grid(5, 0.01, Vec3(0, 0, 0), 0);
  grid(3, 0.004, Vec3(0.005, 0.005, 0.001), 1);
  grid(5, 0.01, Vec3(0.10, 0, 0), 2);
  return p;
}

std::vector<int> all_indices(std::size_t n) {
  std::vector<int> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
  return v;
}

TEST(TripletSameStep, GroupsHoldTheEligiblePointsOfEachStep) {
  const Patches p = three_patches();
  std::vector<int> eligible = all_indices(p.cloud.size());
  eligible.erase(eligible.begin());  // point 0 (step 0) not eligible
  const StepGroups groups(eligible, p.step);
  EXPECT_TRUE(groups.members(0).empty());
  const std::span<const int> step0 = groups.members(1);
  EXPECT_EQ(step0.size(), 24u);
  for (const int i : step0) EXPECT_EQ(p.step[static_cast<std::size_t>(i)], 0);
  EXPECT_EQ(groups.members(25).size(), 9u);   // step 1
  EXPECT_EQ(groups.members(40).size(), 25u);  // step 2
}

TEST(TripletSameStep, EveryTripletLiesInOneStepAndIsSpreadAsRequired) {
  const Patches p = three_patches();
  const std::vector<int> eligible = all_indices(p.cloud.size());
  const StepGroups groups(eligible, p.step);
  const double min_dist = 0.02;
  std::set<int> steps_seen;
  int sampled = 0, mixed_without = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(seed);
    const auto t = sample_triplet_same_step(p.cloud, eligible, groups, min_dist, rng);
    ASSERT_TRUE(t.has_value()) << "seed " << seed;
    ++sampled;
    const int s = p.step[static_cast<std::size_t>((*t)[0])];
    for (int k = 1; k < 3; ++k) EXPECT_EQ(p.step[static_cast<std::size_t>((*t)[k])], s) << "seed " << seed;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) EXPECT_GT((p.cloud[(*t)[a]] - p.cloud[(*t)[b]]).norm(), min_dist);
    steps_seen.insert(s);
    // The thesis's sampler on the same points mixes steps (the reference this test tells apart).
    Rng rng_any(seed);
    const auto any = sample_triplet(p.cloud, eligible, min_dist, rng_any);
    ASSERT_TRUE(any.has_value());
    const int s0 = p.step[static_cast<std::size_t>((*any)[0])];
    mixed_without += (p.step[static_cast<std::size_t>((*any)[1])] != s0 ||
                      p.step[static_cast<std::size_t>((*any)[2])] != s0)
                         ? 1
                         : 0;
  }
  EXPECT_EQ(sampled, 300);
  EXPECT_EQ(steps_seen, (std::set<int>{0, 2}));  // step 1 spans too little for a triplet
  EXPECT_GT(mixed_without, 30);
}

TEST(TripletSameStep, NoStepHoldingATripletGivesNone) {
  // Three points pairwise 5 cm apart, each its own step: any-points sampling finds them, one-step none.
  const Cloud cloud{Vec3(0, 0, 0), Vec3(0.05, 0, 0), Vec3(0, 0.05, 0)};
  const std::vector<int> step{0, 1, 2};
  const std::vector<int> eligible = all_indices(cloud.size());
  const StepGroups groups(eligible, step);
  Rng a(1), b(1);
  EXPECT_TRUE(sample_triplet(cloud, eligible, 0.02, a).has_value());
  EXPECT_FALSE(sample_triplet_same_step(cloud, eligible, groups, 0.02, b).has_value());
}

TEST(TripletSameStep, BatchRansacSamplesWithinStepsOnlyWhenAsked) {
  const database::Database& db = test_support::small_database();
  const Cloud input = test_support::object_cloud(db, "blocks");
  const Cloud free;
  RecognitionParams params = test_support::fast_params();
  params.registrations_per_triplet = 5;
  const std::vector<int> own_step = all_indices(input.size());  // every point its own step
  BatchRansacInput in{input, free};
  in.point_step = &own_step;
  BatchRansacStats stats;
  params.triplet_same_step = true;
  EXPECT_TRUE(batch_ransac(in, db, params, 3, nullptr, &stats).empty());
  EXPECT_EQ(stats.triplets_sampled, 0);
  params.triplet_same_step = false;  // the parameter off: the steps are not used
  EXPECT_FALSE(batch_ransac(in, db, params, 3, nullptr, &stats).empty());
  EXPECT_EQ(stats.triplets_sampled, params.num_triplets);
  const std::vector<int> one_step(input.size(), 7);  // one step: as without steps
  in.point_step = &one_step;
  params.triplet_same_step = true;
  EXPECT_FALSE(batch_ransac(in, db, params, 3, nullptr, &stats).empty());
  EXPECT_EQ(stats.triplets_sampled, params.num_triplets);
  const std::vector<int> wrong_size(3, 0);
  in.point_step = &wrong_size;
  EXPECT_TRUE(batch_ransac(in, db, params, 3, nullptr, &stats).empty());
  EXPECT_NE(stats.message.find("point steps"), std::string::npos) << stats.message;
}

}  // namespace
}  // namespace haptoscope::recognition
