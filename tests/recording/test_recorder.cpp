// The recorder end to end: determinism, presets, movable objects and the EEF error.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/recording/recorder.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/session/session_store.hpp"

namespace fs = std::filesystem;
using namespace haptoscope;

namespace {

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_rec_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    mesh_ = (dir_ / "cube.obj").string();
    std::ofstream obj(mesh_);
    const double h = 0.04;  // 8 cm cube, metres
    for (int i = 0; i < 8; ++i)
      obj << "v " << ((i & 1) ? h : -h) << " " << ((i & 2) ? h : -h) << " " << ((i & 4) ? h : -h) << "\n";
    obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  recording::RecordOptions options(const std::string& preset, const std::string& name, int steps = 4) {
    recording::RecordOptions o;
    o.mesh_path = mesh_;
    o.preset = preset;
    o.steps = steps;
    o.seed = 21;
    o.out_path = (dir_ / name).string();
    return o;
  }
  session::Session record_and_read(const recording::RecordOptions& o) {
    auto summary = recording::record_session(o);
    EXPECT_TRUE(summary.ok()) << (summary.ok() ? "" : summary.error().message);
    auto s = session::read_session(o.out_path);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? std::move(s).value() : session::Session{};
  }

  fs::path dir_;
  std::string mesh_;
};

TEST_F(RecorderTest, SameSeedGivesIdenticalMeasurements) {
  const auto a = record_and_read(options("ground", "a.hsession"));
  const auto b = record_and_read(options("ground", "b.hsession"));
  ASSERT_EQ(a.steps.size(), 4u);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    ASSERT_EQ(a.steps[t].images.size(), b.steps[t].images.size());
    for (std::size_t k = 0; k < a.steps[t].images.size(); ++k) {
      EXPECT_EQ(a.steps[t].images[k].signals, b.steps[t].images[k].signals);
      EXPECT_TRUE(a.steps[t].images[k].T_world_sensor.isApprox(b.steps[t].images[k].T_world_sensor, 0.0));
    }
    EXPECT_EQ(a.steps[t].free_space.points, b.steps[t].free_space.points);
  }
  auto other_seed = options("ground", "c.hsession");
  other_seed.seed = 22;
  const auto c = record_and_read(other_seed);
  EXPECT_NE(a.steps[0].images[0].T_world_sensor.matrix(), c.steps[0].images[0].T_world_sensor.matrix());
}

TEST_F(RecorderTest, GroundUsesSixPadsUnderwaterOne) {
  const auto ground = record_and_read(options("ground", "g.hsession", 2));
  EXPECT_EQ(ground.sensors.size(), 6u);
  EXPECT_EQ(ground.steps[0].images.size(), 6u);
  const auto water = record_and_read(options("underwater", "u.hsession", 2));
  ASSERT_EQ(water.sensors.size(), 1u);
  EXPECT_EQ(water.sensors[0].name, "finger2_distal");
  EXPECT_EQ(water.steps[0].images.size(), 1u);
  // All fingers still sweep free space.
  EXPECT_GT(water.steps[0].free_space.points.size(), 100u);
}

// METHOD.md §7, §10 (thesis §6.4): the object moves at every step after the first, before the grasp,
// so the pads read it at the step's recorded pose; a step invalid at the moved pose (<= 40 contact
// sensels) does not move it (simulated again where the object was; that may then be valid). The true
// contacts' distance to the cube at the recorded pose is not bounded here: a Rotate-and-Touch grasp
// from a wrist pose placed before the object moved can press the pads past the signal peak
// (measured 4-11 mm at some steps; docs/accuracy.md, "Session 5: movable").
TEST_F(RecorderTest, MovableObjectMovesAtValidStepsAndIsReadAtTheNewPose) {
  auto o = options("movable", "m.hsession", 8);
  o.motion_sigma_t = 0.02;
  const auto s = record_and_read(o);
  ASSERT_EQ(s.ground_truth.T_world_object.size(), 8u);
  EXPECT_EQ(s.sensors[0].rows, 27);  // hi-res by default
  int moves = 0, valid = 0;
  for (std::size_t t = 0; t < s.steps.size(); ++t) {
    const auto& T = s.ground_truth.T_world_object;
    std::size_t contacts = 0;
    double on_now = 0.0, on_before = 0.0;
    for (std::size_t k = 0; k < s.steps[t].images.size(); ++k) {
      const auto& image = s.steps[t].images[k];
      sensor::TactileImage truth = image;
      truth.T_world_sensor = session::true_sensor_pose(s, t, image);
      const auto pts = sensor::contact_points_world(truth, s.sensors[k], {});
      contacts += pts.size();
      // Distance of the true contact to the cube's surface (|max-norm - half side| in the object
      // frame) at this step's recorded pose and at the step before's.
      for (const auto& p : pts) {
        on_now += std::abs((T[t].inverse() * p).cwiseAbs().maxCoeff() - 0.04);
        if (t > 0) on_before += std::abs((T[t - 1].inverse() * p).cwiseAbs().maxCoeff() - 0.04);
      }
    }
    EXPECT_EQ(s.steps[t].valid, contacts > 40u) << "step " << t << ": " << contacts << " contact sensels";
    valid += s.steps[t].valid ? 1 : 0;
    if (t == 0) continue;
    const bool moved = !T[t].isApprox(T[t - 1], 1e-12);
    if (!s.steps[t].valid) {
      EXPECT_FALSE(moved) << "an invalid step moved the object: step " << t;
    }
    if (moved) {
      ++moves;
      // The pads read the object at the step's recorded pose, not where it was before the step.
      EXPECT_LT(on_now, on_before) << "step " << t << " read at the old pose";
    }
  }
  EXPECT_GT(moves, 0);
  EXPECT_GT(valid, 2);
}

TEST_F(RecorderTest, EefErrorIsInTheBelievedPoseNotInTheContact) {
  auto o = options("underwater", "e.hsession", 12);  // 1 cm EEF error per axis
  o.T_world_object = geometry::Pose::Identity();
  const auto s = record_and_read(o);
  double believed_off = 0.0, true_off = 0.0;
  int n = 0;
  for (std::size_t t = 0; t < s.steps.size(); ++t) {
    for (const auto& image : s.steps[t].images) {
      sensor::TactileImage truth = image;
      truth.T_world_sensor = session::true_sensor_pose(s, t, image);
      const auto believed_pts = sensor::contact_points_world(image, s.sensors[0], {});
      const auto true_pts = sensor::contact_points_world(truth, s.sensors[0], {});
      for (std::size_t i = 0; i < true_pts.size(); ++i) {
        // Distance to the cube's surface: |max-norm - half side|.
        true_off += std::abs(true_pts[i].cwiseAbs().maxCoeff() - 0.04);
        believed_off += (believed_pts[i] - true_pts[i]).norm();
        ++n;
      }
    }
  }
  ASSERT_GT(n, 20);
  EXPECT_LT(true_off / n, 0.0015);     // on the surface within the sensel noise
  EXPECT_GT(believed_off / n, 0.005);  // the 1 cm per-axis EEF error (mean norm ~1.6 cm)
}

// Underwater: the sensing pad is pressed onto the surface each step (sim/pad_press.hpp). The cube's
// 8 x 8 cm faces are larger than the 60 x 30 mm pad, so a press in the middle of a face compresses
// all 72 sensels (a flat face parallel to the pad, pressed to 75 % at its deepest sensel, compresses
// every sensel; tests/sim/test_pad_press.cpp), and one centred near an edge keeps the part on the
// face. WUC also aims at edges and corners, and a press whose pose would drive a link into the cube
// is refused (the grazing grasp is kept), so not every step is a full patch: the floor asks for a
// third of the steps with half a pad or more and 20 sensels per step on average (the unpressed rigid
// pad gave about 5 per step: a line along its touching edge).
TEST_F(RecorderTest, UnderwaterStepsPressAPatchOfTensOfSensels) {
  auto o = options("underwater", "p.hsession", 12);
  const auto s = record_and_read(o);
  ASSERT_EQ(s.steps.size(), 12u);
  const sensor::SensorModelParams model;
  int patches = 0, total = 0;
  for (const auto& step : s.steps) {
    ASSERT_EQ(step.images.size(), 1u);
    const auto points = sensor::contact_points_world(step.images[0], s.sensors[0], model);
    const int n = static_cast<int>(points.size());
    total += n;
    patches += n >= 36 ? 1 : 0;
  }
  EXPECT_GE(patches, 4) << "steps with at least half the pad in contact";
  EXPECT_GE(total, 12 * 20);
  // Determinism per seed with the press.
  auto again = o;
  again.out_path = (dir_ / "p2.hsession").string();
  const auto s2 = record_and_read(again);
  for (std::size_t t = 0; t < s.steps.size(); ++t) {
    EXPECT_EQ(s.steps[t].images[0].signals, s2.steps[t].images[0].signals);
    EXPECT_TRUE(s.steps[t].T_world_eef.isApprox(s2.steps[t].T_world_eef, 0.0));
  }
}

TEST_F(RecorderTest, BadInputsAreReported) {
  auto o = options("ground", "x.hsession");
  o.mesh_path = (dir_ / "missing.stl").string();
  auto r = recording::record_session(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("missing.stl"), std::string::npos);
  o = options("volcano", "y.hsession");
  r = recording::record_session(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("volcano"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "y.hsession"));
}

}  // namespace
