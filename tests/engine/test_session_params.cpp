// The parameters a run uses on a session (core/engine/session_params.hpp): sigma_eef defaults to "from
// the session" (-1), resolved from the recorder preset's EEF error for static BRICPSF; an explicit value
// wins; the engine runs, hashes and stores the effective values.

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/engine/session_params.hpp"
#include "core/recognition/step_offsets.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/results_store.hpp"
#include "core/session/session_store.hpp"
#include "core/sim/scenario_presets.hpp"
#include "tests/engine/recorded_box_fixture.hpp"

namespace haptoscope::engine {
namespace {

using recognition::Method;
using recognition::RecognitionParams;

session::SessionMetadata recorded(const std::string& preset) {
  session::SessionMetadata m;
  m.preset = preset;
  return m;
}

RecognitionParams with(const std::string& assignment) {
  RecognitionParams p;
  EXPECT_TRUE(recognition::set_param(p, assignment).ok()) << assignment;
  return p;
}

TEST(SessionParams, RecordedEefErrorIsTheRecordersPresetFigure) {
  // The engine's table must say what the simulator draws (core/sim/scenario_presets.cpp).
  ASSERT_FALSE(sim::preset_names().empty());
  for (const std::string& name : sim::preset_names()) {
    auto preset = sim::preset_by_name(name);
    ASSERT_TRUE(preset.ok()) << name;
    EXPECT_DOUBLE_EQ(recorded_eef_sigma(recorded(name)), preset->eef_sigma) << name;
  }
  EXPECT_EQ(recorded_eef_sigma(recorded("hardware")), 0.0);  // nothing recorded
  EXPECT_EQ(recorded_eef_sigma(recorded("")), 0.0);
  EXPECT_EQ(recorded_eef_sigma(recorded("Underwater")), 0.0);  // names are exact
  EXPECT_DOUBLE_EQ(min_recorded_eef_sigma(), recognition::StepOffsetParams{}.sigma_point);
}

TEST(SessionParams, DefaultSigmaEefComesFromTheSessionsPreset) {
  const RecognitionParams defaults;
  EXPECT_LT(defaults.sigma_eef, 0.0) << "the default is 'from the session'";
  const double underwater = sim::preset_by_name("underwater")->eef_sigma;
  ASSERT_GT(underwater, min_recorded_eef_sigma());
  ASSERT_LT(sim::preset_by_name("ground")->eef_sigma, min_recorded_eef_sigma());
  EXPECT_EQ(effective_params(defaults, Method::bricpsf, recorded("underwater")).sigma_eef, underwater);
  EXPECT_EQ(effective_params(defaults, Method::bricpsf, recorded("deep-sea")).sigma_eef, 0.01);
  EXPECT_EQ(effective_params(defaults, Method::bricpsf, recorded("corroded")).sigma_eef, 0.01);
  for (const char* small : {"ground", "movable", "hardware", ""})
    EXPECT_EQ(effective_params(defaults, Method::bricpsf, recorded(small)).sigma_eef, 0.0) << small;
  // The other methods never read it: 0, whatever the session.
  for (Method m : {Method::batch_ransac, Method::batch_ransac_icp, Method::bricpsf_movable, Method::parts})
    EXPECT_EQ(effective_params(defaults, m, recorded("underwater")).sigma_eef, 0.0) << to_string(m);
  // Nothing else changes.
  RecognitionParams back = effective_params(defaults, Method::bricpsf, recorded("underwater"));
  back.sigma_eef = defaults.sigma_eef;
  EXPECT_EQ(recognition::canonical_params(back), recognition::canonical_params(defaults));
}

TEST(SessionParams, AnExplicitValueWins) {
  EXPECT_EQ(effective_params(with("sigma_eef=0"), Method::bricpsf, recorded("underwater")).sigma_eef, 0.0);
  EXPECT_EQ(effective_params(with("sigma_eef=0.004"), Method::bricpsf, recorded("ground")).sigma_eef, 0.004);
  EXPECT_EQ(effective_params(with("sigma_eef=0.02"), Method::bricpsf, recorded("underwater")).sigma_eef,
            0.02);
  EXPECT_EQ(effective_params(with("sigma_eef=0.02"), Method::batch_ransac, recorded("ground")).sigma_eef,
            0.02);
  // A parameter file that names it wins too; one without the key keeps the session's value.
  auto from_file = recognition::params_from_json(R"({"sigma_eef": 0})", "p.json");
  ASSERT_TRUE(from_file.ok()) << from_file.error().message;
  EXPECT_EQ(effective_params(*from_file, Method::bricpsf, recorded("underwater")).sigma_eef, 0.0);
  auto without = recognition::params_from_json(R"({"psi": 0.7})", "p.json");
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(effective_params(*without, Method::bricpsf, recorded("underwater")).sigma_eef, 0.01);
}

TEST(SessionParams, TheHashIsTheEffectiveValuesHash) {
  const RecognitionParams defaults;
  const std::string underwater =
      recognition::params_hash(effective_params(defaults, Method::bricpsf, recorded("underwater")));
  const std::string ground =
      recognition::params_hash(effective_params(defaults, Method::bricpsf, recorded("ground")));
  EXPECT_EQ(underwater, recognition::params_hash(with("sigma_eef=0.01")));
  EXPECT_EQ(ground, recognition::params_hash(with("sigma_eef=0")));  // the thesis' evaluation, r9's key
  EXPECT_NE(underwater, ground);
  EXPECT_NE(recognition::params_hash(defaults), ground);
  EXPECT_NE(recognition::params_hash(defaults), underwater);
}

TEST(SessionParams, FromTheSessionIsAValidValueAndRoundTrips) {
  RecognitionParams p;
  EXPECT_TRUE(recognition::validate(p).ok());
  const Status below = recognition::set_param(p, "sigma_eef", "-1.5");
  ASSERT_FALSE(below.ok());
  EXPECT_NE(below.error().message.find("sigma_eef"), std::string::npos) << below.error().message;
  EXPECT_NE(below.error().message.find("[-1, 1]"), std::string::npos) << below.error().message;
  ASSERT_TRUE(recognition::set_param(p, "sigma_eef=0.01").ok());
  ASSERT_TRUE(recognition::set_param(p, "sigma_eef=-1").ok());  // back to 'from the session'
  EXPECT_EQ(recognition::params_hash(p), recognition::params_hash(RecognitionParams{}));
  auto back = recognition::params_from_json(recognition::params_to_json(RecognitionParams{}));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_LT(back->sigma_eef, 0.0);
  EXPECT_EQ(recognition::params_hash(*back), recognition::params_hash(RecognitionParams{}));
}

// ---------------------------------------------------------------- through the engine

// The fixture's ground box session and database, plus an underwater recording of the same box.
class SessionParamsEngine : public test::RecordedBoxTest<3, 11> {
 protected:
  void SetUp() override {
    test::RecordedBoxTest<3, 11>::SetUp();
    recording::RecordOptions o;
    o.mesh_path = (dir_ / "meshes" / "box.obj").string();
    o.preset = "underwater";
    o.strategy = recording::Strategy::random_grasps;
    o.steps = 3;
    o.seed = 11;
    o.overwrite = true;
    o.out_path = (dir_ / "underwater.hsession").string();
    auto rec = recording::record_session(o);
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    auto s = session::read_session(o.out_path);
    ASSERT_TRUE(s.ok()) << s.error().message;
    underwater_ = std::move(*s);
    ASSERT_EQ(underwater_.metadata.preset, "underwater");
  }

  // A recogniser that records the sigma_eef it was made with and returns no hypotheses.
  class Recording : public recognition::Recognizer {
   public:
    recognition::StepOutput step(const recognition::StepInput& input, const std::atomic<bool>*) override {
      recognition::StepOutput out;
      out.step = input.step;
      return out;
    }
    recognition::Method method() const override { return Method::bricpsf; }
  };
  Engine::RecognizerFactory recording_factory() {
    return [this](Method, const database::Database&, const RecognitionParams& p, std::uint64_t) {
      std::lock_guard lock(mutex_);
      seen_.push_back(p.sigma_eef);
      return std::make_unique<Recording>();
    };
  }

  session::Session underwater_;
  std::mutex mutex_;
  std::vector<double> seen_;
};

TEST_F(SessionParamsEngine, TheRecognizerGetsTheSessionsValueAndTheRunIsKeyedOnIt) {
  Engine engine;
  engine.set_recognizer_factory(recording_factory());
  ASSERT_TRUE(engine.start(underwater_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  const RunSummary a = engine.wait();
  ASSERT_EQ(a.state, RunState::finished) << a.error;
  ASSERT_EQ(seen_, (std::vector<double>{0.01}));
  EXPECT_EQ(a.params.sigma_eef, 0.01);
  EXPECT_EQ(a.params_hash, recognition::params_hash(with("sigma_eef=0.01")));
  ASSERT_TRUE(a.stored) << a.store_error;
  auto stored = session::load_results(underwater_.path, "bricpsf", a.params_hash);
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ(recognition::params_from_json((*stored)->params_json)->sigma_eef, 0.01) << "stored effective";

  // An explicit 0.01 is the same run: served from the table.
  ASSERT_TRUE(engine.start(underwater_, *db_, Method::bricpsf, with("sigma_eef=0.01")).ok());
  const RunSummary b = engine.wait();
  EXPECT_TRUE(b.from_cache);
  EXPECT_EQ(b.params_hash, a.params_hash);

  // An explicit 0 wins over the session: another key, computed with the correction off.
  ASSERT_TRUE(engine.start(underwater_, *db_, Method::bricpsf, with("sigma_eef=0")).ok());
  const RunSummary c = engine.wait();
  EXPECT_FALSE(c.from_cache);
  EXPECT_NE(c.params_hash, a.params_hash);
  EXPECT_EQ(c.params.sigma_eef, 0.0);
  EXPECT_EQ(seen_, (std::vector<double>{0.01, 0.0}));

  // The ground session's default is 0: r9's key.
  ASSERT_TRUE(engine.start(session_, *db_, Method::bricpsf, RecognitionParams{}).ok());
  const RunSummary g = engine.wait();
  ASSERT_EQ(g.state, RunState::finished) << g.error;
  EXPECT_EQ(g.params.sigma_eef, 0.0);
  EXPECT_EQ(g.params_hash, recognition::params_hash(with("sigma_eef=0")));
  EXPECT_EQ(seen_, (std::vector<double>{0.01, 0.0, 0.0}));
}

TEST_F(SessionParamsEngine, RealBricpsfDefaultEqualsTheExplicitValueOnUnderwater) {
  // The default run and `--set sigma_eef=0.01` are one run (same stream, same correction).
  const auto run = [&](const RecognitionParams& p) {
    Engine engine;
    RunOptions o;
    o.use_cache = false;
    o.store = false;
    o.maps = false;
    EXPECT_TRUE(engine.start(underwater_, *db_, Method::bricpsf, p, std::nullopt, o).ok());
    EXPECT_EQ(engine.wait().state, RunState::finished);
    std::vector<std::shared_ptr<const StepResult>> steps;
    for (int k = 0; k < engine.published(); ++k) steps.push_back(engine.at(k));
    return steps;
  };
  RecognitionParams defaults = small_params();
  RecognitionParams explicit_value = small_params();
  explicit_value.sigma_eef = 0.01;
  const auto a = run(defaults), b = run(explicit_value);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k]->hypotheses.size(), b[k]->hypotheses.size()) << "step " << k;
    for (std::size_t i = 0; i < a[k]->hypotheses.size(); ++i) {
      const auto& x = a[k]->hypotheses[i].hypothesis;
      const auto& y = b[k]->hypotheses[i].hypothesis;
      EXPECT_EQ(x.object, y.object);
      EXPECT_EQ(x.weight(), y.weight());
      EXPECT_EQ(std::memcmp(x.T_world_object.matrix().data(), y.T_world_object.matrix().data(),
                            16 * sizeof(double)),
                0);
    }
  }
}

}  // namespace
}  // namespace haptoscope::engine
