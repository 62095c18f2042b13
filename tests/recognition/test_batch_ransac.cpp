// Batch RANSAC (METHOD.md §4): object and pose on noiseless inputs, partial inputs, determinism,
// cancellation, degenerate inputs. A three-object database is built once per suite in memory.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <atomic>
#include <cmath>
#include <future>
#include <numbers>
#include <random>
#include <set>

#include "core/database/object_model.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/icp.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;
using test_support::fast_params;
using test_support::pose_error;
using test_support::random_pose;
using test_support::transformed;

class BatchRansacTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { db_ = &test_support::small_database(); }
  static void TearDownTestSuite() { db_ = nullptr; }
  static const database::Database& db() { return *db_; }
  static int index_of(const std::string& name) { return test_support::index_of(*db_, name); }
  // The object's fine cloud at the PC_cum voxel leaf.
  static Cloud object_cloud(const std::string& name) { return test_support::object_cloud(*db_, name); }

  static const database::Database* db_;
};
const database::Database* BatchRansacTest::db_ = nullptr;

// Batch RANSAC alone registers coarse (5 mm) database points, so its best pose is a few mm off
// (4-10 mm measured over seeds at N = 15, R = 200); "Batch RANSAC + ICP" (§6.1.3) closes the rest.
TEST_F(BatchRansacTest, FindsObjectAndPoseOnFullObjectInput) {
  const int blocks = index_of("blocks");
  const Cloud& model = db().objects[blocks].model.fine_points;
  for (const std::uint64_t seed : {11u, 2u, 3u}) {
    const Pose truth = random_pose(seed);
    const Cloud input = transformed(model, truth);
    const Cloud free;
    BatchRansacStats stats;
    RecognitionParams params = fast_params();
    params.registrations_per_triplet = 200;  // the thesis R: at R = 50 a near-miss pose can win
    const auto hyps = batch_ransac({input, free}, db(), params, seed, nullptr, &stats);
    ASSERT_FALSE(hyps.empty()) << stats.message;
    EXPECT_EQ(stats.triplets_sampled, 15);
    EXPECT_EQ(stats.triplets_processed, 15);
    EXPECT_EQ(stats.registrations + stats.failed_registrations, 15 * 200);
    EXPECT_EQ(static_cast<int>(hyps.size()), stats.registrations);
    for (std::size_t i = 1; i < hyps.size(); ++i) EXPECT_FALSE(ranks_before(hyps[i], hyps[i - 1]));

    const Hypothesis& best = hyps.front();
    ASSERT_EQ(best.object, blocks) << "seed " << seed;
    EXPECT_EQ(best.origin, HypothesisOrigin::ransac);
    EXPECT_EQ(best.id, static_cast<std::int64_t>(best.triplet) * 200 + best.sample);
    // Batch RANSAC alone is unstable (thesis §6.1.4): its top-1 pose may be a near miss whose weight
    // is within rounding of the right one's. What it must deliver is the right pose among its top
    // hypotheses: refine the top 10 with ICP (as Batch RANSAC + ICP does) and re-rank them by weight.
    double best_log_weight = -std::numeric_limits<double>::infinity();
    Pose chosen = best.T_world_object;
    double closest_raw = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < std::min<std::size_t>(10, hyps.size()); ++k) {
      if (hyps[k].object != blocks) continue;
      closest_raw = std::min(closest_raw, pose_error(model, truth, hyps[k].T_world_object));
      const IcpResult refined =
          align_icp(input, db().objects[blocks].fine_tree, hyps[k].T_world_object, icp_params(params));
      const Evaluation e = evaluate(refined.T_world_object, input, free,
                                    db().objects[blocks].model.distance_field, evaluation_params(params));
      if (e.log_weight > best_log_weight) {
        best_log_weight = e.log_weight;
        chosen = refined.T_world_object;
      }
    }
    EXPECT_LT(closest_raw, 0.015) << "seed " << seed;  // a coarse (5 mm database points) pose is there
    EXPECT_LT(pose_error(model, truth, chosen), 0.005) << "seed " << seed;
  }
}

TEST_F(BatchRansacTest, FindsTheMugAmongTheObjects) {
  const Cloud input = transformed(db().objects[index_of("mug")].model.fine_points, random_pose(21));
  const Cloud free;
  for (const std::uint64_t seed : {1u, 2u}) {
    const auto hyps = batch_ransac({input, free}, db(), fast_params(), seed);
    ASSERT_FALSE(hyps.empty());
    EXPECT_EQ(hyps.front().object, index_of("mug")) << "seed " << seed;
  }
}

TEST_F(BatchRansacTest, PartialPatchRanksRightObjectInTopFew) {
  const Pose truth = random_pose(99);
  const Cloud full = object_cloud("blocks");
  // The points within 5 cm of a corner region: one side of the object, as a few touches would give.
  const Vec3 centre(-0.04, 0.0, 0.0);
  Cloud patch;
  for (const Vec3& p : full)
    if ((p - centre).norm() < 0.06) patch.push_back(truth * p);
  ASSERT_GT(patch.size(), 30u);
  const Cloud free;
  const auto hyps = batch_ransac({patch, free}, db(), fast_params(), 5);
  ASSERT_FALSE(hyps.empty());
  bool found = false;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, hyps.size()); ++i)
    found |= hyps[i].object == index_of("blocks");
  EXPECT_TRUE(found);
}

TEST_F(BatchRansacTest, DeterministicForASeedIndependentOfThreads) {
  const Cloud input = transformed(object_cloud("mug"), random_pose(3));
  const Cloud free;
  RecognitionParams p = fast_params();
  p.registrations_per_triplet = 20;
  const auto a = batch_ransac({input, free}, db(), p, 42, nullptr, nullptr, 2);
  const auto b = batch_ransac({input, free}, db(), p, 42, nullptr, nullptr, 1);
  const auto c = batch_ransac({input, free}, db(), p, 43, nullptr, nullptr, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_EQ(a[i].evaluation.log_weight, b[i].evaluation.log_weight);
    EXPECT_TRUE(a[i].T_world_object.matrix() == b[i].T_world_object.matrix());
  }
  std::set<std::int64_t> ids_a, ids_c;
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; i < std::min(a.size(), c.size()) && !differs; ++i)
    differs = !(a[i].T_world_object.matrix() == c[i].T_world_object.matrix());
  EXPECT_TRUE(differs);
}

TEST_F(BatchRansacTest, CancellationStopsEarly) {
  const Cloud input = transformed(object_cloud("blocks"), random_pose(4));
  const Cloud free;
  std::atomic<bool> cancel{true};
  BatchRansacStats stats;
  const auto hyps = batch_ransac({input, free}, db(), fast_params(), 1, &cancel, &stats);
  EXPECT_TRUE(hyps.empty());
  EXPECT_TRUE(stats.cancelled);
  EXPECT_EQ(stats.triplets_processed, 0);
  EXPECT_EQ(stats.triplets_sampled, 15);
}

TEST_F(BatchRansacTest, TooSmallInputGivesEmptyResult) {
  const Cloud free;
  const Cloud two = {Vec3(0, 0, 0), Vec3(0.05, 0, 0)};
  BatchRansacStats stats;
  EXPECT_TRUE(batch_ransac({two, free}, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_FALSE(stats.message.empty());
  // A 1 cm blob: no triplet pairwise 2 cm apart.
  Cloud blob;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) blob.emplace_back(0.0025 * i, 0.0025 * j, 0.0);
  EXPECT_TRUE(batch_ransac({blob, free}, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_EQ(stats.triplets_sampled, 0);
  EXPECT_FALSE(stats.message.empty());
  const Cloud none;
  EXPECT_TRUE(batch_ransac({none, free}, db(), fast_params(), 1).empty());
}

TEST_F(BatchRansacTest, BoundaryMaskExcludesTripletMembers) {
  const Cloud input = transformed(object_cloud("blocks"), random_pose(8));
  const Cloud free;
  const std::vector<std::uint8_t> all_boundary(input.size(), 1);
  BatchRansacInput in{input, free};
  in.boundary = &all_boundary;
  BatchRansacStats stats;
  EXPECT_TRUE(batch_ransac(in, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_EQ(stats.eligible_points, 0);
}

TEST_F(BatchRansacTest, FreeSpaceEntersTheWeight) {
  const Pose truth = random_pose(12);
  const Cloud input = transformed(object_cloud("blocks"), truth);
  const Cloud free = input;  // free space on the surface: the right pose is penalised (Eq 5.3, 5.4)
  RecognitionParams p = fast_params();
  p.registrations_per_triplet = 10;
  const auto with = batch_ransac({input, free}, db(), p, 2);
  ASSERT_FALSE(with.empty());
  EXPECT_GT(with.front().evaluation.free_points, 0);
  p.use_free_space = false;
  const auto without = batch_ransac({input, free}, db(), p, 2);
  ASSERT_FALSE(without.empty());
  for (const Hypothesis& h : without) EXPECT_EQ(h.evaluation.wt_free, 1.0);
}

}  // namespace
}  // namespace haptoscope::recognition
