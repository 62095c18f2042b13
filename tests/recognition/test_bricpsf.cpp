// BRICPSF, static objects (METHOD.md §6, Algorithm 1): a correct hypothesis is kept once it exists,
// stable ids and per-step history, the ICP limit in the evolution, determinism, the Psi split,
// cancellation.

#include <gtest/gtest.h>

#include <algorithm>

#include <atomic>
#include <set>

#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

RecognitionParams bricpsf_params() {
  RecognitionParams p = fast_params();
  p.registrations_per_triplet = 200;  // the thesis R (at R = 50 a near-miss pose can win)
  p.num_hypotheses = 20;
  p.psi = 0.8;
  p.use_free_space = false;
  return p;
}

TEST(Bricpsf, KeepsACorrectHypothesisOnceItExists) {
  const database::Database& db = small_database();
  const int blocks = index_of(db, "blocks");
  const Cloud& model = db.objects[static_cast<std::size_t>(blocks)].model.fine_points;
  for (const std::uint64_t seed : {1u, 4u}) {
    const Pose truth = random_pose(100 + seed);
    const Cloud input = transformed(object_cloud(db, "blocks"), truth);
    const RecognitionParams params = bricpsf_params();
    auto r = make_recognizer(Method::bricpsf, db, params, seed);
    ASSERT_EQ(r->method(), Method::bricpsf);
    const auto out = run_static(*r, input, 3);
    for (const StepOutput& o : out) {
      ASSERT_FALSE(o.ranked.empty());
      EXPECT_LE(o.ranked.size(), 20u);
      EXPECT_FALSE(o.cancelled);
      EXPECT_EQ(o.ranked.front().hypothesis.object, blocks) << "seed " << seed << " step " << o.step;
      for (std::size_t i = 1; i < o.ranked.size(); ++i)
        EXPECT_FALSE(ranks_before(o.ranked[i].hypothesis, o.ranked[i - 1].hypothesis));
      for (std::size_t i = 0; i < o.ranked.size(); ++i) {  // every hypothesis recorded this step
        ASSERT_FALSE(o.ranked[i].history.empty());
        EXPECT_EQ(o.ranked[i].history.back().step, o.step);
        EXPECT_EQ(o.ranked[i].history.back().rank, static_cast<int>(i));
        EXPECT_EQ(o.ranked[i].history.back().weight, o.ranked[i].hypothesis.evaluation.weight);
      }
    }
    // A correct hypothesis, once it exists, is kept: it stays in the state (same id, or merged into an
    // older correct one, pose right). It
    // is the one of the right object with the smallest pose error < 3 mm at the first step that has
    // one (step 0 or 1; which RANSAC draw lands within 3 mm depends on the database's clouds). The
    // top-1 of later steps is a step-0 hypothesis evolved with ICP (several correct hypotheses
    // converge to the same pose, so which of them ranks first may change), one history entry per step.
    const TrackedHypothesis* correct0 = nullptr;
    int next = 0;  // the step after the one where correct0 was found
    for (; next < 2 && correct0 == nullptr; ++next)
      for (const TrackedHypothesis& h : out[static_cast<std::size_t>(next)].ranked)
        if (h.hypothesis.object == blocks && pose_error(model, truth, h.hypothesis.T_world_object) < 0.003 &&
            (correct0 == nullptr || pose_error(model, truth, h.hypothesis.T_world_object) <
                                        pose_error(model, truth, correct0->hypothesis.T_world_object)))
          correct0 = &h;
    ASSERT_NE(correct0, nullptr) << "seed " << seed << ": no correct hypothesis at step 0 or 1";
    const std::int64_t id0 = correct0->hypothesis.id;
    for (int t = next; t < 3; ++t) {
      const auto& state = out[static_cast<std::size_t>(t)].ranked;
      // id0 itself, or an older hypothesis of the right object that it converged onto under ICP and
      // was merged into (drop_near_duplicates keeps the oldest of near-identical ones, §5.3.1).
      const auto kept = std::find_if(state.begin(), state.end(), [&](const TrackedHypothesis& h) {
        return h.hypothesis.id == id0 || (h.hypothesis.id < id0 && h.hypothesis.object == blocks &&
                                          pose_error(model, truth, h.hypothesis.T_world_object) < 0.003);
      });
      ASSERT_NE(kept, state.end()) << "seed " << seed << " step " << t;
      EXPECT_EQ(kept->hypothesis.object, blocks);
      EXPECT_LT(pose_error(model, truth, kept->hypothesis.T_world_object), 0.003) << "seed " << seed;
      const TrackedHypothesis& top = state.front();
      EXPECT_EQ(top.hypothesis.origin, HypothesisOrigin::evolved);
      EXPECT_EQ(top.hypothesis.origin_step, 0);
      ASSERT_EQ(top.history.size(), static_cast<std::size_t>(t + 1));
      for (int k = 0; k <= t; ++k) EXPECT_EQ(top.history[static_cast<std::size_t>(k)].step, k);
    }
    EXPECT_EQ(out[0].ranked.front().hypothesis.origin, HypothesisOrigin::ransac);
    EXPECT_EQ(out[0].ranked.front().hypothesis.origin_step, 0);
    EXPECT_LT(pose_error(model, truth, out[2].ranked.front().hypothesis.T_world_object), 0.003)
        << "seed " << seed;
    // Ids are unique within a state.
    std::set<std::int64_t> ids;
    for (const auto& h : out[2].ranked) EXPECT_TRUE(ids.insert(h.hypothesis.id).second);
  }
}

TEST(Bricpsf, StateHoldsPsiSplitOfEvolvedAndNew) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "mug"), random_pose(7));
  RecognitionParams params = bricpsf_params();
  params.registrations_per_triplet = 50;
  params.num_hypotheses = 10;
  params.psi = 0.75;  // round(7.5) = 8 evolved, 2 new
  auto r = make_recognizer(Method::bricpsf, db, params, 3);
  const auto out = run_static(*r, input, 2);
  ASSERT_EQ(out[0].ranked.size(), 10u);
  ASSERT_EQ(out[1].ranked.size(), 10u);
  int evolved = 0, fresh = 0;
  for (const auto& h : out[1].ranked) {
    if (h.hypothesis.origin == HypothesisOrigin::evolved) {
      ++evolved;
      EXPECT_EQ(h.hypothesis.origin_step, 0);
    } else {
      ++fresh;
      EXPECT_EQ(h.hypothesis.origin_step, 1);
      EXPECT_EQ(h.history.size(), 1u);
    }
  }
  // At most 8 evolved (near-identical copies are dropped, their slots go to Batch RANSAC), at least 2 new.
  EXPECT_LE(evolved, 8);
  EXPECT_GT(evolved, 0);
  EXPECT_GE(fresh, 2);
}

TEST(Bricpsf, EvolutionRespectsTheIcpLimit) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "blocks"), random_pose(31));
  RecognitionParams params = bricpsf_params();
  params.registrations_per_triplet = 50;
  params.icp_max_translation = 0.001;
  params.icp_max_rotation = 0.01;
  auto r = make_recognizer(Method::bricpsf, db, params, 5);
  const auto out = run_static(*r, input, 3);
  double largest = 0.0;
  for (int t = 1; t < 3; ++t) {
    int evolved = 0;
    for (const auto& h : out[static_cast<std::size_t>(t)].ranked)
      evolved += h.hypothesis.origin == HypothesisOrigin::evolved;
    EXPECT_GT(evolved, 0);
    largest = std::max(largest, expect_within_icp_limit(out[static_cast<std::size_t>(t)], 0.001, 0.01));
  }
  EXPECT_GT(largest, 0.0009);  // the limit was reached: it bounded something
}

TEST(Bricpsf, DeterministicForASeed) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "mug"), random_pose(3));
  RecognitionParams params = bricpsf_params();
  params.registrations_per_triplet = 30;
  params.use_free_space = true;
  const Cloud free = {Vec3(0.4, 0.0, 0.3), Vec3(0.5, 0.1, 0.2)};
  auto a = make_recognizer(Method::bricpsf, db, params, 42);
  auto b = make_recognizer(Method::bricpsf, db, params, 42);
  auto c = make_recognizer(Method::bricpsf, db, params, 43);
  const auto oa = run_static(*a, input, 3, free);
  const auto ob = run_static(*b, input, 3, free);
  const auto oc = run_static(*c, input, 3, free);
  for (int t = 0; t < 3; ++t)
    expect_same_ranked(oa[static_cast<std::size_t>(t)], ob[static_cast<std::size_t>(t)]);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(oa[0].ranked.size(), oc[0].ranked.size()); ++i)
    differs |= !(oa[0].ranked[i].hypothesis.T_world_object.matrix() ==
                 oc[0].ranked[i].hypothesis.T_world_object.matrix());
  EXPECT_TRUE(differs);
  // The parameters enter the seed too (params_hash): another value, other draws.
  RecognitionParams other = params;
  other.d_outlier = 0.19;
  auto d = make_recognizer(Method::bricpsf, db, other, 42);
  const auto od = run_static(*d, input, 1, free);
  differs = false;
  for (std::size_t i = 0; i < std::min(oa[0].ranked.size(), od[0].ranked.size()); ++i)
    differs |= !(oa[0].ranked[i].hypothesis.T_world_object.matrix() ==
                 od[0].ranked[i].hypothesis.T_world_object.matrix());
  EXPECT_TRUE(differs);
}

TEST(Bricpsf, CancelledStepKeepsTheState) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "blocks"), random_pose(9));
  RecognitionParams params = bricpsf_params();
  params.registrations_per_triplet = 20;
  auto r = make_recognizer(Method::bricpsf, db, params, 1);
  StepInput in;
  in.contact_cloud = &input;
  const StepOutput first = r->step(in, nullptr);
  ASSERT_FALSE(first.ranked.empty());
  std::atomic<bool> cancel{true};
  in.step = 1;
  const StepOutput second = r->step(in, &cancel);
  EXPECT_TRUE(second.cancelled);
  StepOutput expected = first;
  expected.step = 1;
  expect_same_ranked(expected, second);
}

TEST(Bricpsf, InvalidOrEmptyStepKeepsTheState) {
  const database::Database& db = small_database();
  const Cloud input = transformed(object_cloud(db, "blocks"), random_pose(10));
  RecognitionParams params = bricpsf_params();
  params.registrations_per_triplet = 20;
  auto r = make_recognizer(Method::bricpsf, db, params, 1);
  StepInput in;
  in.contact_cloud = &input;
  const StepOutput first = r->step(in, nullptr);
  in.step = 1;
  in.valid = false;
  const StepOutput second = r->step(in, nullptr);
  ASSERT_EQ(second.ranked.size(), first.ranked.size());
  for (std::size_t i = 0; i < first.ranked.size(); ++i) {
    EXPECT_EQ(second.ranked[i].hypothesis.id, first.ranked[i].hypothesis.id);
    EXPECT_TRUE(second.ranked[i].hypothesis.T_world_object.matrix() ==
                first.ranked[i].hypothesis.T_world_object.matrix());
    ASSERT_EQ(second.ranked[i].history.size(), 2u);
    EXPECT_EQ(second.ranked[i].history.back().step, 1);
  }
  // Before any input: an empty state, no crash.
  auto fresh = make_recognizer(Method::bricpsf, db, params, 1);
  StepInput none;
  EXPECT_TRUE(fresh->step(none, nullptr).ranked.empty());
}

}  // namespace
}  // namespace haptoscope::recognition
