// The engine: metrics on hand-made cases, mechanics with a fake recogniser (cancellation, cache,
// progress), and the real methods end to end (determinism, cache hit) on a tiny recorded session.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <thread>

#include "core/engine/engine.hpp"
#include "core/session/results_store.hpp"
#include "core/session/session_store.hpp"
#include "tests/engine/recorded_box_fixture.hpp"

namespace haptoscope::engine {
namespace {

using recognition::Method;
using recognition::RecognitionParams;
using recognition::TrackedHypothesis;

bool bits_equal_pose(const geometry::Pose& a, const geometry::Pose& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

// ---------------------------------------------------------------- metrics

TrackedHypothesis hyp(int object, const geometry::Pose& T) {
  TrackedHypothesis t;
  t.hypothesis.object = object;
  t.hypothesis.T_world_object = T;
  return t;
}

TEST(Metrics, PoseErrorOfAKnownOffsetIsAnalytic) {
  const geometry::Cloud points = {{0.01, 0, 0}, {0, 0.02, 0}, {0, 0, 0.03}, {-0.01, -0.01, 0.0}};
  const geometry::Pose T_true = geometry::pose_from_xyz_rpy(0.3, -0.1, 0.2, 0.4, -0.2, 1.0);
  // A pure translation error of (3, 0, 4) mm in the world: every point moves 5 mm.
  geometry::Pose T_est = T_true;
  T_est.pretranslate(geometry::Vec3(0.003, 0.0, 0.004));
  EXPECT_NEAR(pose_error(points, T_true, T_est), 0.005, 1e-12);
  EXPECT_NEAR(position_error(T_true, T_est), 0.005, 1e-12);
  EXPECT_NEAR(orientation_error(T_true, T_est), 0.0, 1e-7);

  // A rotation by theta about the object's z axis through its origin: a point at radius r (from the
  // z axis) moves 2 r sin(theta / 2); the points above have radii 0.01, 0.02, 0, sqrt(2) * 0.01.
  const double theta = 0.3;
  const geometry::Pose T_rot = T_true * geometry::pose_from_xyz_rpy(0, 0, 0, 0, 0, theta);
  const double chord = 2.0 * std::sin(theta / 2.0);
  const double expected = chord * (0.01 + 0.02 + 0.0 + std::sqrt(2.0) * 0.01) / 4.0;
  EXPECT_NEAR(pose_error(points, T_true, T_rot), expected, 1e-12);
  EXPECT_NEAR(position_error(T_true, T_rot), 0.0, 1e-12);
  EXPECT_NEAR(orientation_error(T_true, T_rot), theta, 1e-9);

  // step_metrics: top-1 correct -> the values; wrong object on top -> the bounds, rank of the truth.
  GroundTruthMetrics m = step_metrics({hyp(2, T_est), hyp(1, T_true)}, 2, points, T_true);
  EXPECT_TRUE(m.correct);
  EXPECT_EQ(m.true_rank, 0);
  EXPECT_NEAR(m.pose_error_m, 0.005, 1e-12);
  m = step_metrics({hyp(1, T_true), hyp(0, T_true), hyp(2, T_est)}, 2, points, T_true);
  EXPECT_FALSE(m.correct);
  EXPECT_EQ(m.true_rank, 2);
  EXPECT_EQ(m.pose_error_m, kPoseErrorBound);
  EXPECT_EQ(m.position_error_m, kPositionErrorBound);
  EXPECT_EQ(m.orientation_error_rad, kOrientationErrorBound);
  m = step_metrics({hyp(1, T_true)}, -1, points, T_true);  // the true object is not in the database
  EXPECT_EQ(m.true_rank, -1);
  EXPECT_EQ(m.pose_error_m, kPoseErrorBound);
  // A correct object far off is bounded at 4 cm.
  geometry::Pose T_far = T_true;
  T_far.pretranslate(geometry::Vec3(0.5, 0, 0));
  m = step_metrics({hyp(2, T_far)}, 2, points, T_true);
  EXPECT_TRUE(m.correct);
  EXPECT_EQ(m.pose_error_m, kPoseErrorBound);
  EXPECT_EQ(m.position_error_m, kPositionErrorBound);
}

// A cylinder surface (radius r, height h, the object's z axis) sampled densely on a grid of angles.
geometry::Cloud cylinder_points(double r, double h, int around, int along) {
  geometry::Cloud points;
  for (int i = 0; i < around; ++i)
    for (int k = 0; k < along; ++k) {
      const double a = 2.0 * std::numbers::pi * i / around;
      points.emplace_back(r * std::cos(a), r * std::sin(a), h * (k / (along - 1.0) - 0.5));
    }
  return points;
}

TEST(Metrics, SymmetricPoseErrorFactorsOutARotationAboutTheCylinderAxis) {
  const double r = 0.03;
  const int around = 360;  // 1 degree between samples: a chord of 0.52 mm at r = 3 cm
  const geometry::Cloud points = cylinder_points(r, 0.10, around, 21);
  const geometry::KdTree tree(points);
  const geometry::Pose T_true = geometry::pose_from_xyz_rpy(0.3, -0.1, 0.2, 0.4, -0.2, 1.0);

  // Turned by 90.5 degrees about the axis: every point moves a chord 2 r sin(theta / 2) (§11 error),
  // but lands halfway between two samples of the same surface: ADD-S = the distance to the nearest
  // sample, r * 2 sin(0.25 deg), about 0.26 mm.
  const double theta = (90.0 + 0.5) * std::numbers::pi / 180.0;
  const geometry::Pose T_turned = T_true * geometry::pose_from_xyz_rpy(0, 0, 0, 0, 0, theta);
  EXPECT_NEAR(pose_error(points, T_true, T_turned), 2.0 * r * std::sin(theta / 2.0), 1e-12);  // 42 mm
  const double half_step = 2.0 * r * std::sin(0.25 * std::numbers::pi / 180.0);
  EXPECT_NEAR(symmetric_pose_error(points, tree, T_true, T_turned), half_step, 1e-6);

  // A translation along the axis by 3 mm: the end rings move off the surface, the rest stays on it;
  // the §11 error is exactly 3 mm and ADD-S is smaller but not zero.
  geometry::Pose T_shift = T_true * geometry::pose_from_xyz_rpy(0, 0, 0.003, 0, 0, 0);
  EXPECT_NEAR(pose_error(points, T_true, T_shift), 0.003, 1e-12);
  const double shift = symmetric_pose_error(points, tree, T_true, T_shift);
  EXPECT_GT(shift, 0.0);
  EXPECT_LT(shift, 0.003);

  // A radial offset of 2 mm is not a symmetry: ADD-S >= the offset minus the far side's approach,
  // and ADD-S never exceeds the §11 error (the true point itself is a candidate).
  geometry::Pose T_radial = T_true * geometry::pose_from_xyz_rpy(0.002, 0, 0, 0, 0, 0);
  const double radial = symmetric_pose_error(points, tree, T_true, T_radial);
  EXPECT_GT(radial, 0.0005);
  EXPECT_LE(radial, pose_error(points, T_true, T_radial) + 1e-12);

  // step_metrics reports both; the top-1 turned cylinder: §11 error bounded at 4 cm, ADD-S ~0.
  const GroundTruthMetrics m = step_metrics({hyp(0, T_turned)}, 0, points, T_true, &tree);
  EXPECT_TRUE(m.correct);
  EXPECT_EQ(m.pose_error_m, kPoseErrorBound);
  EXPECT_NEAR(m.symmetric_pose_error_m, half_step, 1e-6);
  // Without a tree (built inside), the same figure; a wrong object gets the bound.
  EXPECT_EQ(step_metrics({hyp(0, T_turned)}, 0, points, T_true).symmetric_pose_error_m,
            m.symmetric_pose_error_m);
  EXPECT_EQ(step_metrics({hyp(1, T_turned)}, 0, points, T_true).symmetric_pose_error_m, kPoseErrorBound);
}

// ---------------------------------------------------------------- fixtures

// One recorded session (box, ground preset, 4 steps) and one small database (box, slab) for the whole
// suite; each test copies the session so the results table starts empty
// (tests/engine/recorded_box_fixture.hpp).
using EngineTest = test::RecordedBoxTest<4, 7>;

// A recogniser that proposes object 0 at a fixed pose, counts its calls and can be slow: delay_ms
// per step, or kUntilCancelled (the step ends only on cancel; a 10-minute hang guard). `saw_cancel`
// is set when a step ended because of the cancel flag.
constexpr int kUntilCancelled = -1;

class FakeRecognizer : public recognition::Recognizer {
 public:
  FakeRecognizer(std::atomic<int>* calls, int delay_ms, std::atomic<bool>* saw_cancel)
      : calls_(calls), delay_ms_(delay_ms), saw_cancel_(saw_cancel) {}
  recognition::StepOutput step(const recognition::StepInput& input,
                               const std::atomic<bool>* cancel) override {
    ++*calls_;
    recognition::StepOutput out;
    out.step = input.step;
    const int delay_ms = delay_ms_ == kUntilCancelled ? 600000 : delay_ms_;
    for (int i = 0; i < delay_ms; ++i) {
      if (cancel != nullptr && cancel->load()) {
        if (saw_cancel_ != nullptr) *saw_cancel_ = true;
        out.cancelled = true;
        return out;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (int i = 0; i < 2; ++i) {
      TrackedHypothesis t;
      t.hypothesis.id = 100 + i;
      t.hypothesis.object = i;
      t.hypothesis.T_world_object = geometry::pose_from_xyz_rpy(0.01 * i, 0, 0, 0, 0, 0.1 * input.step);
      t.hypothesis.evaluation.weight = 0.5 - 0.1 * i;
      t.hypothesis.evaluation.log_weight = std::log(0.5 - 0.1 * i);
      t.hypothesis.origin_step = 0;
      t.history.push_back(
          {input.step, 0.5 - 0.1 * i, 0.5, 1.0, std::log(0.5 - 0.1 * i), i, geometry::Pose::Identity()});
      out.ranked.push_back(t);
    }
    out.times.total_ms = 1.0;
    return out;
  }
  recognition::Method method() const override { return recognition::Method::bricpsf; }

 private:
  std::atomic<int>* calls_;
  int delay_ms_;
  std::atomic<bool>* saw_cancel_;
};

Engine::RecognizerFactory fake_factory(std::atomic<int>* calls, int delay_ms,
                                       std::atomic<bool>* saw_cancel = nullptr) {
  return [calls, delay_ms, saw_cancel](Method, const database::Database&, const RecognitionParams&,
                                       std::uint64_t) {
    return std::make_unique<FakeRecognizer>(calls, delay_ms, saw_cancel);
  };
}

// ---------------------------------------------------------------- mechanics (fake recogniser)

// The results key of a default bricpsf run on the fixture's ground session: the effective parameters'
// hash (session_params.hpp; sigma_eef from the session's preset, 0 for ground).
std::string default_key() {
  session::SessionMetadata ground;
  ground.preset = "ground";
  return recognition::params_hash(effective_params(RecognitionParams{}, Method::bricpsf, ground));
}

TEST_F(EngineTest, FakeRunPublishesEveryStepStoresAndServesFromCache) {
  std::atomic<int> calls{0};
  std::vector<int> progress;
  Engine engine;
  engine.set_recognizer_factory(fake_factory(&calls, 0));
  engine.set_progress([&](int step, int steps) {
    progress.push_back(step);
    EXPECT_EQ(steps, 4);
  });
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  RunSummary s = engine.wait();
  EXPECT_EQ(s.state, RunState::finished) << s.error;
  EXPECT_TRUE(s.stored) << s.store_error;
  EXPECT_FALSE(s.from_cache);
  EXPECT_EQ(s.recognizer_steps, 4);
  EXPECT_EQ(calls.load(), 4);
  EXPECT_EQ(s.seed, 7u);  // the session's seed
  EXPECT_EQ(progress, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(engine.published(), 4);
  auto last = engine.latest();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->step, 3);
  EXPECT_TRUE(last->has_maps);
  EXPECT_FALSE(last->cumulative_cloud.empty());
  EXPECT_EQ(last->acquired_step.size(), last->cumulative_cloud.size());
  ASSERT_TRUE(last->metrics.has_value());
  EXPECT_EQ(last->object_names.front(), db_->objects[0].info.name);

  auto stored = session::load_results(path_, "bricpsf", default_key());
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  ASSERT_TRUE(stored->has_value());
  EXPECT_EQ((*stored)->steps.size(), 4u);
  EXPECT_EQ((*stored)->database, db_->info.content_hash);

  // Same key again: published from the table, the recogniser never runs.
  std::vector<std::shared_ptr<const StepResult>> first;
  for (int k = 0; k < 4; ++k) first.push_back(engine.at(k));
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  s = engine.wait();
  EXPECT_EQ(s.state, RunState::finished);
  EXPECT_TRUE(s.from_cache) << s.cache_error;
  EXPECT_EQ(s.recognizer_steps, 0);
  EXPECT_EQ(calls.load(), 4);
  ASSERT_EQ(engine.published(), 4);
  for (int k = 0; k < 4; ++k) {
    auto r = engine.at(k);
    ASSERT_NE(r, nullptr);
    EXPECT_TRUE(r->from_cache);
    EXPECT_TRUE(r->has_maps);
    EXPECT_EQ(r->cumulative_cloud.size(), first[static_cast<std::size_t>(k)]->cumulative_cloud.size());
    ASSERT_EQ(r->hypotheses.size(), 2u);
    EXPECT_EQ(r->hypotheses[0].hypothesis.id, 100);
    EXPECT_TRUE(bits_equal_pose(r->hypotheses[0].hypothesis.T_world_object,
                                first[static_cast<std::size_t>(k)]->hypotheses[0].hypothesis.T_world_object));
    EXPECT_EQ(r->hypotheses[0].history.size(), static_cast<std::size_t>(k + 1));  // rebuilt lineage
    ASSERT_TRUE(r->metrics.has_value());
    EXPECT_EQ(r->metrics->true_rank, first[static_cast<std::size_t>(k)]->metrics->true_rank);
  }

  // Another seed or parameter set is another run.
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}, 99).ok());
  s = engine.wait();
  EXPECT_FALSE(s.from_cache);
  EXPECT_EQ(s.recognizer_steps, 4);
}

// A run stored by code of another results revision (e.g. before a fix that changes results) is
// recomputed, not served; the recomputed run carries the current revision.
TEST_F(EngineTest, StoredRunOfAnotherCodeRevisionIsRecomputed) {
  std::atomic<int> calls{0};
  Engine engine;
  engine.set_recognizer_factory(fake_factory(&calls, 0));
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  ASSERT_EQ(engine.wait().state, RunState::finished);
  const std::string hash = default_key();
  auto stored = session::load_results(path_, "bricpsf", hash);
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ((*stored)->revision, kResultsRevision);

  session::StoredRun old = **stored;
  old.revision = "";  // as written before revisions were recorded
  ASSERT_TRUE(session::store_results(path_, old).ok());
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  const RunSummary s = engine.wait();
  EXPECT_FALSE(s.from_cache);
  EXPECT_EQ(s.recognizer_steps, 4);
  EXPECT_EQ(calls.load(), 8);
  stored = session::load_results(path_, "bricpsf", hash);
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ((*stored)->revision, kResultsRevision);
}

TEST_F(EngineTest, CancelStopsTheRunAndStoresNothing) {
  std::atomic<int> calls{0};
  std::atomic<bool> saw_cancel{false};
  Engine engine;
  // The first step never ends by itself: the run can only finish through the cancel flag reaching
  // the method mid-step (no clock involved; the fake's hang guard is 10 minutes).
  engine.set_recognizer_factory(fake_factory(&calls, kUntilCancelled, &saw_cancel));
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  EXPECT_TRUE(engine.running());
  while (calls.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  engine.cancel();
  const RunSummary s = engine.wait();
  EXPECT_TRUE(saw_cancel.load()) << "the step ended without seeing the cancel flag";
  EXPECT_EQ(calls.load(), 1);  // no further step was started
  EXPECT_FALSE(engine.running());
  EXPECT_EQ(s.state, RunState::cancelled);
  EXPECT_EQ(engine.published(), 0);
  EXPECT_FALSE(s.stored);
  auto stored = session::load_results(path_, "bricpsf", default_key());
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  EXPECT_FALSE(stored->has_value());
}

TEST_F(EngineTest, BadParametersAndLayoutsAreRefusedBeforeStarting) {
  Engine engine;
  RecognitionParams p;
  p.psi = 2.0;
  Status s = engine.start(session_, *db_, Method::bricpsf, p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("psi"), std::string::npos) << s.error().message;

  p = RecognitionParams{};
  p.feature_radius = 0.015;
  s = engine.start(session_, *db_, Method::bricpsf, p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("feature_radius"), std::string::npos) << s.error().message;

  session::Session no_contact = session_;
  for (auto& sensor : no_contact.sensors) sensor.used_for_contact = false;
  s = engine.start(no_contact, *db_, Method::bricpsf, RecognitionParams{});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("used_for_contact"), std::string::npos) << s.error().message;
  EXPECT_FALSE(engine.running());
}

// ---------------------------------------------------------------- the real methods

void expect_same_hypotheses(const StepResult& a, const StepResult& b) {
  ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size()) << "step " << a.step;
  for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
    const auto& x = a.hypotheses[i].hypothesis;
    const auto& y = b.hypotheses[i].hypothesis;
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.object, y.object);
    EXPECT_TRUE(bits_equal_pose(x.T_world_object, y.T_world_object)) << "step " << a.step << " rank " << i;
    EXPECT_EQ(std::memcmp(&x.evaluation.weight, &y.evaluation.weight, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&x.evaluation.log_weight, &y.evaluation.log_weight, sizeof(double)), 0);
  }
}

TEST_F(EngineTest, RealMethodIsDeterministicAndCached) {
  const RecognitionParams p = small_params();
  Engine a, b;
  RunOptions no_cache;
  no_cache.use_cache = false;
  no_cache.store = false;
  ASSERT_TRUE(a.start(session_, *db_, Method::bricpsf, p, std::nullopt, no_cache).ok());
  ASSERT_TRUE(b.start(session_, *db_, Method::bricpsf, p).ok());  // runs and stores
  const RunSummary sa = a.wait();
  const RunSummary sb = b.wait();
  ASSERT_EQ(sa.state, RunState::finished) << sa.error;
  ASSERT_EQ(sb.state, RunState::finished) << sb.error;
  EXPECT_TRUE(sb.stored) << sb.store_error;
  ASSERT_EQ(a.published(), 4);
  ASSERT_EQ(b.published(), 4);
  for (int k = 0; k < 4; ++k) {
    auto ra = a.at(k);
    auto rb = b.at(k);
    expect_same_hypotheses(*ra, *rb);
    EXPECT_EQ(ra->cumulative_cloud, rb->cumulative_cloud);
    ASSERT_TRUE(ra->metrics.has_value());
    EXPECT_EQ(ra->metrics->true_rank, rb->metrics->true_rank);
    EXPECT_EQ(ra->metrics->pose_error_m, rb->metrics->pose_error_m);
  }

  EXPECT_FALSE(a.latest()->hypotheses.empty());  // step 0 may have too few contacts for a triplet

  // Cache hit: the same key publishes the stored run bit-identically without running the method.
  ASSERT_TRUE(b.start(session_, *db_, Method::bricpsf, p).ok());
  const RunSummary sc = b.wait();
  EXPECT_TRUE(sc.from_cache) << sc.cache_error;
  EXPECT_EQ(sc.recognizer_steps, 0);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(b.at(k)->from_cache);
    expect_same_hypotheses(*a.at(k), *b.at(k));
    EXPECT_EQ(a.at(k)->metrics->pose_error_m, b.at(k)->metrics->pose_error_m);
    const auto& ha = a.at(k)->hypotheses;
    const auto& hb = b.at(k)->hypotheses;
    for (std::size_t i = 0; i < std::min(ha.size(), hb.size()); ++i) {
      ASSERT_FALSE(hb[i].history.empty());
      EXPECT_EQ(hb[i].history.back().rank, static_cast<int>(i));
      EXPECT_EQ(hb[i].history.back().step, k);
      ASSERT_FALSE(ha[i].history.empty());
      EXPECT_TRUE(bits_equal_pose(ha[i].history.back().icp_correction, hb[i].history.back().icp_correction))
          << "step " << k << " rank " << i;
      EXPECT_EQ(ha[i].history.size(), hb[i].history.size()) << "step " << k << " rank " << i;
    }
  }
}

}  // namespace
}  // namespace haptoscope::engine
