// BRICPSF for movable objects (METHOD.md §7, thesis §5.5): the pose follows a known motion and the
// hypothesis' own map stays aligned to the object; Eq 5.5 / 5.6 in the weights; invalid steps keep the
// state; determinism.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

// The object moves by this (object frame) between steps: 4-5 mm and ~0.05 rad, within max_motion.
Pose step_motion() { return geometry::pose_from_xyz_rpy(0.004, 0.002, -0.003, 0.03, -0.02, 0.04); }

StepOutput movable_step(Recognizer& r, int t, const Cloud& pc_new, bool valid = true) {
  StepInput in;
  in.step = t;
  in.valid = valid;
  in.new_points = &pc_new;
  return r.step(in, nullptr);
}

// Mean distance of map points (world) to the object's surface at the true pose.
double map_misalignment(const database::DatabaseObject& object, const Pose& truth, const Cloud& map) {
  const Pose inv = truth.inverse(Eigen::Isometry);
  double sum = 0.0;
  for (const Vec3& p : map) sum += object.fine_tree.nearest(inv * p).distance;
  return map.empty() ? 1.0 : sum / static_cast<double>(map.size());
}

TEST(BricpsfMovable, PoseFollowsAKnownMotionAndMapStaysAligned) {
  const database::Database& db = small_database();
  const int blocks = index_of(db, "blocks");
  const database::DatabaseObject& object = db.objects[static_cast<std::size_t>(blocks)];
  const Cloud& model = object.model.fine_points;
  const Cloud shape = object_cloud(db, "blocks");
  const RecognitionParams params = movable_params();
  auto r = make_recognizer(Method::bricpsf_movable, db, params, 7);
  ASSERT_EQ(r->method(), Method::bricpsf_movable);
  Pose truth = random_pose(77);
  // The voxel filter itself puts centroids off the surface at edges: the floor of the misalignment.
  const double floor =
      map_misalignment(object, truth, geometry::voxel_grid_filter(transformed(shape, truth), 0.005));
  // The top-1 is the right object at every step. Its pose is not asserted: Eq 5.6 ranks evolved
  // hypotheses of the same age by map size, and in this all-points-every-step scenario a misaligned
  // map (a wrong pose that ICP drags along) covers more voxels than an aligned one, so a 7 cm-off
  // near-symmetric pose of "blocks" can lead (measured; see the report). Instead the best-ranked
  // correct hypothesis is followed: once it exists (step 1) it stays, keeps its id (or gives way to an
  // older near-identical one), follows the motion and keeps its map aligned. The map bound is the
  // voxel floor + 3 mm: §5.5 moves the map by the whole ICP change dT, which also contains the
  // correction of the hypothesis' initial pose error (Batch RANSAC: a few mm), so that error stays
  // baked into the oldest map points (measured 2.5-3.3 mm at a 0.7 mm floor).
  std::int64_t tracked = -1;
  for (int t = 0; t < 4; ++t) {
    if (t > 0) truth = truth * step_motion();
    const StepOutput out = movable_step(*r, t, transformed(shape, truth));
    ASSERT_FALSE(out.ranked.empty()) << "step " << t;
    EXPECT_EQ(out.ranked.front().hypothesis.object, blocks) << "step " << t;
    EXPECT_EQ(out.ranked.front().hypothesis.evaluation.wt_free, 1.0);  // no free space
    const TrackedHypothesis* h = nullptr;
    for (const auto& x : out.ranked)
      if (x.hypothesis.object == blocks && pose_error(model, truth, x.hypothesis.T_world_object) < 0.003) {
        h = &x;
        break;
      }
    if (t == 0) continue;  // Batch RANSAC alone: a few mm off
    ASSERT_NE(h, nullptr) << "no correct hypothesis at step " << t;
    const double err = pose_error(model, truth, h->hypothesis.T_world_object);
    const double misalignment = map_misalignment(object, truth, h->map);
    std::printf(
        "step %d: id %lld rank %d pose error %.2f mm, map %zu points misaligned %.2f mm (floor %.2f)\n", t,
        static_cast<long long>(h->hypothesis.id), h->history.back().rank, 1e3 * err, h->map.size(),
        1e3 * misalignment, 1e3 * floor);
    EXPECT_LT(misalignment, floor + 0.003) << "step " << t;
    EXPECT_EQ(h->history.back().step, t);
    if (t == 1) tracked = h->hypothesis.id;
    // The hypothesis followed since step 1, if still in the state, followed the motion too.
    for (const auto& x : out.ranked)
      if (x.hypothesis.id == tracked && t > 1) {
        EXPECT_EQ(x.hypothesis.origin, HypothesisOrigin::evolved);
        EXPECT_LT(pose_error(model, truth, x.hypothesis.T_world_object), 0.003) << "step " << t;
        EXPECT_LT(map_misalignment(object, truth, x.map), floor + 0.003) << "step " << t;
        EXPECT_EQ(x.history.size(), static_cast<std::size_t>(t - x.hypothesis.origin_step + 1));
      }
  }
}

TEST(BricpsfMovable, WeightsFollowEq55And56) {
  const database::Database& db = small_database();
  const Cloud shape = object_cloud(db, "mug");
  RecognitionParams params = movable_params();
  params.registrations_per_triplet = 40;
  auto r = make_recognizer(Method::bricpsf_movable, db, params, 2);
  const Pose truth = random_pose(5);
  const StepOutput first = movable_step(*r, 0, transformed(shape, truth));
  ASSERT_FALSE(first.ranked.empty());
  // Step 0: every map is PC_new (same size), so penalty_pts = 1 and penalty_icp = 1: wt = wt_cont.
  for (const auto& h : first.ranked) {
    EXPECT_DOUBLE_EQ(h.hypothesis.evaluation.weight, h.hypothesis.evaluation.wt_cont);
    EXPECT_EQ(h.map.size(), first.ranked.front().map.size());
  }
  // Step 1 with a part of the object only: the maps differ in size; the weight is at most wt_cont
  // and at least 0.8 * 0.9 * wt_cont (Eq 5.5 with the Eq 5.6 and penalty_icp bounds).
  Cloud part;
  for (const Vec3& p : shape)
    if (p.z() > 0.0) part.push_back(truth * p);
  const StepOutput second = movable_step(*r, 1, part);
  ASSERT_FALSE(second.ranked.empty());
  for (const auto& h : second.ranked) {
    const Evaluation& ev = h.hypothesis.evaluation;
    EXPECT_LE(ev.weight, ev.wt_cont * (1.0 + 1e-12));
    EXPECT_GE(ev.weight, 0.8 * 0.9 * ev.wt_cont * (1.0 - 1e-12));
    EXPECT_DOUBLE_EQ(ev.log_weight, std::log(ev.weight));
  }
  // Eq 5.6's pts are the measured points that contributed since the hypothesis' origin step (the
  // Decision in bricpsf_movable.cpp), not its map's voxel count: every hypothesis from step 0 has
  // seen both clouds (pts_max: penalty_pts = 1, so weight = penalty_icp * wt_cont with penalty_icp
  // 1 or 0.9) although their maps differ in size; the new ones of step 1 only PC_new (pts_min: 0.8).
  int evolved = 0, fresh = 0;
  bool map_sizes_differ = false;
  for (const auto& h : second.ranked) {
    const Evaluation& ev = h.hypothesis.evaluation;
    const double ratio = ev.weight / ev.wt_cont;
    if (h.hypothesis.origin_step == 0) {
      ++evolved;
      EXPECT_TRUE(std::abs(ratio - 1.0) < 1e-9 || std::abs(ratio - 0.9) < 1e-9) << ratio;
      map_sizes_differ = map_sizes_differ || h.map.size() != second.ranked.front().map.size();
    } else {
      ++fresh;
      EXPECT_EQ(h.hypothesis.origin_step, 1);
      EXPECT_NEAR(ratio, 0.8, 1e-9);
    }
  }
  EXPECT_GT(evolved, 0);
  EXPECT_GT(fresh, 0);
  EXPECT_TRUE(map_sizes_differ) << "the voxel count would have given intermediate penalties";
}

TEST(BricpsfMovable, InvalidStepKeepsTheState) {
  const database::Database& db = small_database();
  const Cloud shape = object_cloud(db, "blocks");
  RecognitionParams params = movable_params();
  params.registrations_per_triplet = 40;
  auto r = make_recognizer(Method::bricpsf_movable, db, params, 3);
  const Pose truth = random_pose(8);
  const StepOutput first = movable_step(*r, 0, transformed(shape, truth));
  ASSERT_FALSE(first.ranked.empty());
  // StepInput.valid false, then too few points (<= min_valid_points), even if moved.
  const StepOutput second = movable_step(*r, 1, transformed(shape, truth * step_motion()), false);
  Cloud few(shape.begin(), shape.begin() + params.min_valid_points);
  const StepOutput third = movable_step(*r, 2, transformed(few, truth * step_motion()));
  for (const StepOutput* o : {&second, &third}) {
    ASSERT_EQ(o->ranked.size(), first.ranked.size());
    for (std::size_t i = 0; i < first.ranked.size(); ++i) {
      const TrackedHypothesis& a = first.ranked[i];
      const TrackedHypothesis& b = o->ranked[i];
      EXPECT_EQ(a.hypothesis.id, b.hypothesis.id);
      EXPECT_TRUE(a.hypothesis.T_world_object.matrix() == b.hypothesis.T_world_object.matrix());
      EXPECT_EQ(a.hypothesis.evaluation.weight, b.hypothesis.evaluation.weight);
      EXPECT_EQ(a.map, b.map);
      EXPECT_EQ(b.history.back().step, o->step);
      EXPECT_TRUE(b.history.back().icp_correction.matrix() == Pose::Identity().matrix());
    }
  }
  EXPECT_EQ(third.ranked.front().history.size(), 3u);
}

TEST(BricpsfMovable, DeterministicForASeed) {
  const database::Database& db = small_database();
  const Cloud shape = object_cloud(db, "blocks");
  RecognitionParams params = movable_params();
  params.registrations_per_triplet = 30;
  auto a = make_recognizer(Method::bricpsf_movable, db, params, 11);
  auto b = make_recognizer(Method::bricpsf_movable, db, params, 11);
  Pose truth = random_pose(12);
  for (int t = 0; t < 3; ++t) {
    if (t > 0) truth = truth * step_motion();
    const Cloud in = transformed(shape, truth);
    expect_same_ranked(movable_step(*a, t, in), movable_step(*b, t, in));
  }
}

TEST(BricpsfMovable, MotionEstimateLimitedToThreeTimesTheMaximumMotion) {
  const database::Database& db = small_database();
  const Cloud shape = object_cloud(db, "blocks");
  RecognitionParams params = movable_params();
  params.registrations_per_triplet = 40;
  params.max_motion = 0.002;
  params.max_motion_rotation = 0.02;
  auto r = make_recognizer(Method::bricpsf_movable, db, params, 4);
  const Pose truth = random_pose(21);
  (void)movable_step(*r, 0, transformed(shape, truth));
  // A motion beyond the limit (2 cm): every estimate stays within 3x the maximum motion.
  const StepOutput out =
      movable_step(*r, 1, transformed(shape, truth * geometry::pose_from_xyz_rpy(0.02, 0, 0, 0, 0, 0)));
  int evolved = 0;
  for (const auto& h : out.ranked) evolved += h.hypothesis.origin == HypothesisOrigin::evolved;
  EXPECT_GT(evolved, 0);
  EXPECT_GT(expect_within_icp_limit(out, 3 * 0.002, 3 * 0.02), 0.0059);
}

// max_fresh_per_object_movable (a project choice, bricpsf_movable.cpp): the first step's state (the np
// best Batch RANSAC hypotheses) and each later step's new hypotheses hold at most that many per object;
// without the limit the same input fills the state with more of one object.
TEST(BricpsfMovable, NewHypothesesAtMostMaxFreshPerObject) {
  const database::Database& db = small_database();
  const Cloud shape = object_cloud(db, "blocks");
  const auto most_of_one_object = [&](const StepOutput& out, int step_born) {
    std::vector<int> count(db.objects.size(), 0);
    int most = 0;
    for (const TrackedHypothesis& th : out.ranked)
      if (th.hypothesis.origin_step == step_born)
        most = std::max(most, ++count[static_cast<std::size_t>(th.hypothesis.object)]);
    return most;
  };
  for (const int cap : {0, 2}) {
    RecognitionParams params = movable_params();
    params.max_fresh_per_object_movable = cap;
    auto r = make_recognizer(Method::bricpsf_movable, db, params, 5);
    Pose truth = random_pose(6);
    const StepOutput first = movable_step(*r, 0, transformed(shape, truth));
    truth = truth * step_motion();
    const StepOutput second = movable_step(*r, 1, transformed(shape, truth));
    ASSERT_FALSE(first.ranked.empty());
    if (cap == 0) {
      EXPECT_GT(most_of_one_object(first, 0), 2);  // the limit below has something to limit
      EXPECT_EQ(first.ranked.size(), static_cast<std::size_t>(params.num_hypotheses));
    } else {
      EXPECT_LE(most_of_one_object(first, 0), cap);
      EXPECT_LE(most_of_one_object(second, 1), cap);
      EXPECT_LE(first.ranked.size(), static_cast<std::size_t>(cap) * db.objects.size());
    }
  }
}

}  // namespace
}  // namespace haptoscope::recognition
