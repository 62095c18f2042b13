// BRICPSF for movable objects on partial, moving measurements (METHOD.md §7): Eq 5.5's ranking lets a
// new hypothesis that fits overtake an old one whose map stopped fitting (d_outlier_movable, the
// Decision in bricpsf_movable.cpp), and a small end-to-end check with a floor that a broken pipeline
// cannot pass (grasp-like patches of an object that moves by sigma_t = 1 cm, 5 deg per step).

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

StepOutput movable_step(Recognizer& r, int t, const Cloud& pc_new) {
  StepInput in;
  in.step = t;
  in.new_points = &pc_new;
  return r.step(in, nullptr);
}

// A grasp-like measurement: the points of `shape` (object frame) within `radius` of `count` random
// points of it, at pose T, with 0.5 mm noise per axis.
Cloud patches(const Cloud& shape, const Pose& T, int count, double radius, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, shape.size() - 1);
  std::normal_distribution<double> noise(0.0, 0.0005);
  Cloud out;
  for (int c = 0; c < count; ++c) {
    const Vec3 centre = shape[pick(rng)];
    for (const Vec3& p : shape)
      if ((p - centre).norm() < radius) out.push_back(T * p + Vec3(noise(rng), noise(rng), noise(rng)));
  }
  return out;
}

// The object's motion of one step: N(0, 1 cm) per axis, N(0, 5 deg) per rotation axis about its
// origin, in the world frame (the recorder's movable preset, METHOD.md §10).
Pose moved(const Pose& T, std::mt19937_64& rng) {
  std::normal_distribution<double> t(0.0, 0.01), r(0.0, 5.0 * std::numbers::pi / 180.0);
  const Pose M = geometry::pose_from_xyz_rpy(t(rng), t(rng), t(rng), r(rng), r(rng), r(rng));
  Pose out = Pose::Identity();
  out.linear() = M.linear() * T.linear();
  out.translation() = T.translation() + M.translation();
  return out;
}

// The measurements come from the mug for two steps, then from the blocks (the object the robot holds
// was not the one first believed). Every hypothesis of steps 0-1 has seen more points than the new
// ones (Eq 5.6: penalty_pts 1.0 against 0.8 for the newest), so only the fit (wt_cont) can let the
// blocks lead. With d_outlier_movable = 1 cm it does within a few steps; with the static methods'
// 0.20 m wt_cont is ~0.999 for any map that roughly fits and the old mug hypotheses keep the lead:
// the failure diagnosed on the movable sessions (docs/accuracy.md, "Session 5: movable").
int steps_until_blocks_lead(double d_outlier_movable, std::uint64_t seed) {
  const database::Database& db = small_database();
  const int blocks = index_of(db, "blocks");
  const Cloud mug = object_cloud(db, "mug", 0.003), block_shape = object_cloud(db, "blocks", 0.003);
  RecognitionParams params = movable_params();
  params.d_outlier_movable = d_outlier_movable;
  // The thesis's proposals (no limit per object): the first states then hold mug hypotheses only. With
  // max_fresh_per_object_movable's 3 per object, blocks hypotheses enter the first state too and lead
  // at either scale (that limit's own test: BricpsfMovable.NewHypothesesAtMostMaxFreshPerObject).
  params.max_fresh_per_object_movable = 0;
  auto r = make_recognizer(Method::bricpsf_movable, db, params, seed);
  std::mt19937_64 rng(seed);
  Pose T_mug = random_pose(seed + 1), T_blocks = random_pose(seed + 2);
  for (int t = 0; t < 8; ++t) {
    const Cloud pc = t < 2 ? patches(mug, T_mug, 3, 0.03, rng) : patches(block_shape, T_blocks, 3, 0.03, rng);
    const StepOutput out = movable_step(*r, t, pc);
    if (t >= 2 && !out.ranked.empty() && out.ranked.front().hypothesis.object == blocks) return t;
    T_mug = moved(T_mug, rng);
    if (t >= 2) T_blocks = moved(T_blocks, rng);
  }
  return -1;
}

TEST(BricpsfMovableRanking, Eq55LetsANewFittingHypothesisOvertakeAnOldOneThatStoppedFitting) {
  int led_default = 0, led_thesis_scale = 0;
  for (const std::uint64_t seed : {31u, 32u, 33u}) {
    const int a = steps_until_blocks_lead(RecognitionParams{}.d_outlier_movable, seed);
    const int b = steps_until_blocks_lead(0.20, seed);
    std::printf("seed %llu: blocks lead from step %d (d_outlier_movable default), %d (0.20 m)\n",
                static_cast<unsigned long long>(seed), a, b);
    led_default += a >= 0 ? 1 : 0;
    led_thesis_scale += b >= 0 ? 1 : 0;
  }
  EXPECT_EQ(led_default, 3);
  EXPECT_LT(led_thesis_scale, led_default);
}

// End to end: asymmetric objects (blocks, mug), three runs each, 8 steps of three 3 cm patches of
// the moving object. The floor: at the last step at least 5 of the 6 runs have the right object on
// top (by chance 1/3 per run: 5 or 6 of 6 with probability 13/729 < 2 %), and at least 5 of the 6 have
// it on top within 1 cm (METHOD.md §11 pose error; the movable target; a wrongly composed
// motion or map drifts by the accumulated motion, ~3 cm after 8 steps, and fails every run). One run
// of six may keep a wrong pose of the right object: with the geometric candidates
// (geometric_registrations_movable = 25, r7) blocks seed 42 ends 70 mm off — its first step proposes the
// blocks only at a 70 mm pose that fits the three patches, and Eq 5.6 keeps that hypothesis above the
// near-true one born a step later although the latter's wt_cont is higher from step 2 on (penalty_pts
// 0.96; docs/accuracy.md "Session 8: movable"). The mean over the correct runs, the floor before, is
// decided by such one run.
TEST(BricpsfMovableRanking, EndToEndFloorOnMovingPatches) {
  const database::Database& db = small_database();
  int correct = 0, within_1cm = 0, runs = 0;
  for (const char* name : {"blocks", "mug"}) {
    const int object = index_of(db, name);
    const Cloud shape = object_cloud(db, name, 0.003);
    const Cloud& model = db.objects[static_cast<std::size_t>(object)].model.fine_points;
    for (const std::uint64_t seed : {41u, 42u, 43u}) {
      auto r = make_recognizer(Method::bricpsf_movable, db, movable_params(), seed);
      std::mt19937_64 rng(seed * 7);
      Pose truth = random_pose(seed + 100);
      StepOutput out;
      for (int t = 0; t < 8; ++t) {
        if (t > 0) truth = moved(truth, rng);
        out = movable_step(*r, t, patches(shape, truth, 3, 0.03, rng));
      }
      ++runs;
      ASSERT_FALSE(out.ranked.empty());
      const Hypothesis& top = out.ranked.front().hypothesis;
      const double err = pose_error(model, truth, top.T_world_object);
      std::printf("%s seed %llu: top-1 %s, pose error %.1f mm\n", name, static_cast<unsigned long long>(seed),
                  db.objects[static_cast<std::size_t>(top.object)].info.name.c_str(), 1e3 * err);
      if (top.object == object) {
        ++correct;
        within_1cm += err <= 0.01 ? 1 : 0;
      }
    }
  }
  EXPECT_GE(correct, 5) << "of " << runs;
  EXPECT_GE(within_1cm, 5) << "of " << runs << " right and within 1 cm";
}

}  // namespace
}  // namespace haptoscope::recognition
