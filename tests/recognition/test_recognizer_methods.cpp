// The method names, make_recognizer, Batch RANSAC alone and Batch RANSAC + ICP (thesis §6.1.3, §6.1.4).

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

TEST(RecognizerMethods, ParseMethodRoundTrip) {
  for (const Method m :
       {Method::batch_ransac, Method::batch_ransac_icp, Method::bricpsf, Method::bricpsf_movable}) {
    Method parsed = Method::bricpsf;
    ASSERT_TRUE(parse_method(to_string(m), parsed)) << to_string(m);
    EXPECT_EQ(parsed, m);
  }
  EXPECT_STREQ(to_string(Method::batch_ransac), "batch-ransac");
  EXPECT_STREQ(to_string(Method::batch_ransac_icp), "batch-ransac-icp");
  EXPECT_STREQ(to_string(Method::bricpsf), "bricpsf");
  EXPECT_STREQ(to_string(Method::bricpsf_movable), "bricpsf-movable");
}

TEST(RecognizerMethods, ParseMethodRejectsUnknownNames) {
  for (const std::string bad :
       {"", "BRICPSF", "bricpsf ", "batch_ransac", "ransac", "bricpsf-static", "icp"}) {
    Method out = Method::bricpsf_movable;
    EXPECT_FALSE(parse_method(bad, out)) << bad;
    EXPECT_EQ(out, Method::bricpsf_movable) << "unchanged on failure";
  }
}

TEST(RecognizerMethods, MakeRecognizerGivesEachMethod) {
  const database::Database& db = small_database();
  for (const Method m :
       {Method::batch_ransac, Method::batch_ransac_icp, Method::bricpsf, Method::bricpsf_movable}) {
    auto r = make_recognizer(m, db, RecognitionParams{}, 1);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->method(), m);
  }
}

TEST(RecognizerMethods, BatchRansacHasNoMemoryButIds) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "mug"), random_pose(2));
  RecognitionParams params = fast_params();
  params.num_hypotheses = 10;
  auto r = make_recognizer(Method::batch_ransac, db, params, 9);
  const auto out = run_static(*r, input, 2);
  ASSERT_EQ(out[0].ranked.size(), 10u);
  ASSERT_EQ(out[1].ranked.size(), 10u);
  std::set<std::int64_t> ids0;
  for (const auto& h : out[0].ranked) ids0.insert(h.hypothesis.id);
  for (const auto& h : out[1].ranked) {
    EXPECT_EQ(ids0.count(h.hypothesis.id), 0u);  // new ids every step
    EXPECT_EQ(h.hypothesis.origin, HypothesisOrigin::ransac);
    EXPECT_EQ(h.hypothesis.origin_step, 1);
    EXPECT_EQ(h.history.size(), 1u);
    EXPECT_TRUE(h.history.back().icp_correction.matrix() == Pose::Identity().matrix());
  }
  EXPECT_GT(out[0].times.total_ms, 0.0);
  EXPECT_GT(out[0].times.ransac_ms + out[0].times.evaluation_ms, 0.0);
}

// §6.1.4: ICP on the top np hypotheses of Batch RANSAC (same seed: the same Batch RANSAC draws)
// lowers the pose error of the top-1 (METHOD.md §11 mean point distance).
TEST(RecognizerMethods, BatchRansacIcpImprovesThePoseOverBatchRansac) {
  const database::Database& db = small_database();
  const int blocks = index_of(db, "blocks");
  const Cloud& model = db.objects[static_cast<std::size_t>(blocks)].model.fine_points;
  RecognitionParams params = fast_params();
  params.registrations_per_triplet = 200;
  params.num_hypotheses = 10;
  params.use_free_space = false;
  double sum_ransac = 0.0, sum_icp = 0.0;
  int n = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const Pose truth = random_pose(200 + seed);
    const Cloud input = transformed(object_cloud(db, "blocks"), truth);
    auto plain = make_recognizer(Method::batch_ransac, db, params, seed);
    auto icp = make_recognizer(Method::batch_ransac_icp, db, params, seed);
    const StepOutput a = run_static(*plain, input, 1).front();
    const StepOutput b = run_static(*icp, input, 1).front();
    ASSERT_FALSE(a.ranked.empty());
    ASSERT_FALSE(b.ranked.empty());
    ASSERT_EQ(a.ranked.front().hypothesis.object, blocks) << "seed " << seed;
    ASSERT_EQ(b.ranked.front().hypothesis.object, blocks) << "seed " << seed;
    const double ea = pose_error(model, truth, a.ranked.front().hypothesis.T_world_object);
    const double eb = pose_error(model, truth, b.ranked.front().hypothesis.T_world_object);
    sum_ransac += ea;
    sum_icp += eb;
    ++n;
    EXPECT_GT(b.times.icp_ms, 0.0);
    expect_within_icp_limit(b, params.icp_max_translation, params.icp_max_rotation);
    std::printf("seed %d: batch-ransac %.2f mm, batch-ransac-icp %.2f mm\n", static_cast<int>(seed), 1e3 * ea,
                1e3 * eb);
  }
  const double mean_ransac = sum_ransac / n, mean_icp = sum_icp / n;
  std::printf("mean pose error: batch-ransac %.2f mm, batch-ransac-icp %.2f mm\n", 1e3 * mean_ransac,
              1e3 * mean_icp);
  EXPECT_LT(mean_icp, mean_ransac);
  EXPECT_LT(mean_icp, 0.003);
}

}  // namespace
}  // namespace haptoscope::recognition
