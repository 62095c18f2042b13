// The results table: store / load round trip, replacement by key, coexistence of parameter sets,
// measurements untouched, corrupt payloads named.

#include "core/session/results_store.hpp"
#include "tests/session/session_test_util.hpp"

namespace haptoscope::session::test {
namespace {

using Results = SessionTest;

StoredRun make_run(const std::string& hash, int steps, double salt) {
  StoredRun run;
  run.method = "bricpsf";
  run.params_hash = hash;
  run.params_json = "{\n  \"psi\": 0.8\n}";
  run.seed = 0xF00DCAFEDEADBEEFull;
  run.database = "abc123";
  for (int k = 0; k < steps; ++k) {
    StoredStep s;
    s.step = k;
    s.valid = k != 1;
    s.time_ms = 12.25 + k + salt;
    s.stages.mapping_ms = 1.0 / 3.0;
    s.stages.ransac_ms = 7.125;
    for (int r = 0; r < 3; ++r) {
      StoredHypothesis h;
      h.rank = r + 1;
      h.id = 1000 * k + r;
      h.object = r == 0 ? "mug" : "box";
      h.weight = 0.1 * (3 - r) + salt;
      h.wt_cont = 1.0 / (r + 3.0);
      h.wt_free = r == 2 ? 0.0 : 0.999;
      h.log_weight = -1e-300 * r - 17.5;
      h.T_world_object = geometry::to_row_major(make_object_pose(10 * k + r));
      h.origin = r == 0 ? "evolved" : "ransac";
      h.origin_step = k - r;
      h.icp_correction = geometry::to_row_major(make_object_pose(77 + r));
      s.hypotheses.push_back(h);
    }
    run.steps.push_back(s);
  }
  return run;
}

void expect_runs_equal(const StoredRun& a, const StoredRun& b) {
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.params_hash, b.params_hash);
  EXPECT_EQ(a.params_json, b.params_json);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.database, b.database);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const StoredStep& x = a.steps[k];
    const StoredStep& y = b.steps[k];
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.valid, y.valid);
    EXPECT_TRUE(bits_equal(x.time_ms, y.time_ms));
    EXPECT_TRUE(bits_equal(x.stages.mapping_ms, y.stages.mapping_ms));
    EXPECT_TRUE(bits_equal(x.stages.ransac_ms, y.stages.ransac_ms));
    ASSERT_EQ(x.hypotheses.size(), y.hypotheses.size());
    for (std::size_t i = 0; i < x.hypotheses.size(); ++i) {
      const StoredHypothesis& p = x.hypotheses[i];
      const StoredHypothesis& q = y.hypotheses[i];
      EXPECT_EQ(p.rank, q.rank);
      EXPECT_EQ(p.id, q.id);
      EXPECT_EQ(p.object, q.object);
      EXPECT_TRUE(bits_equal(p.weight, q.weight));
      EXPECT_TRUE(bits_equal(p.wt_cont, q.wt_cont));
      EXPECT_TRUE(bits_equal(p.wt_free, q.wt_free));
      EXPECT_TRUE(bits_equal(p.log_weight, q.log_weight));
      EXPECT_TRUE(bits_equal(p.T_world_object, q.T_world_object));  // doubles round-trip exactly
      EXPECT_EQ(p.origin, q.origin);
      EXPECT_EQ(p.origin_step, q.origin_step);
      EXPECT_TRUE(bits_equal(p.icp_correction, q.icp_correction));
    }
  }
}

TEST_F(Results, RoundTripIsBitExact) {
  const std::string path = write_session("r.hsession", 3);
  auto none = load_results(path, "bricpsf", "00ff");
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_FALSE(none->has_value());

  const StoredRun run = make_run("00ff", 3, 0.0);
  Status s = store_results(path, run);
  ASSERT_TRUE(s.ok()) << s.error().message;
  auto loaded = load_results(path, "bricpsf", "00ff");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_TRUE(loaded->has_value());
  expect_runs_equal(**loaded, run);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));  // still one self-contained file
}

TEST_F(Results, SameKeyIsReplacedOtherKeysCoexist) {
  const std::string path = write_session("r.hsession", 4);
  ASSERT_TRUE(store_results(path, make_run("aaaa", 4, 0.0)).ok());
  ASSERT_TRUE(store_results(path, make_run("bbbb", 2, 0.5)).ok());
  StoredRun other_method = make_run("aaaa", 1, 0.75);
  other_method.method = "batch-ransac";
  ASSERT_TRUE(store_results(path, other_method).ok());
  const StoredRun replacement = make_run("aaaa", 2, 0.25);  // fewer steps: old rows must go
  ASSERT_TRUE(store_results(path, replacement).ok());

  auto a = load_results(path, "bricpsf", "aaaa");
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(a->has_value());
  expect_runs_equal(**a, replacement);
  auto b = load_results(path, "bricpsf", "bbbb");
  ASSERT_TRUE(b.ok() && b->has_value());
  expect_runs_equal(**b, make_run("bbbb", 2, 0.5));
  auto c = load_results(path, "batch-ransac", "aaaa");
  ASSERT_TRUE(c.ok() && c->has_value());
  expect_runs_equal(**c, other_method);
}

TEST_F(Results, MeasurementsAreUntouched) {
  const std::string path = write_session("r.hsession", 3);
  auto before = read_session(path);
  ASSERT_TRUE(before.ok()) << before.error().message;
  ASSERT_TRUE(store_results(path, make_run("aaaa", 3, 0.0)).ok());
  ASSERT_TRUE(store_results(path, make_run("aaaa", 3, 1.0)).ok());
  auto after = read_session(path);
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_EQ(after->metadata.seed, before->metadata.seed);
  EXPECT_EQ(after->metadata.notes, before->metadata.notes);
  ASSERT_EQ(after->sensors.size(), before->sensors.size());
  for (std::size_t i = 0; i < before->sensors.size(); ++i)
    expect_sensor_equal(after->sensors[i], before->sensors[i]);
  ASSERT_EQ(after->steps.size(), before->steps.size());
  for (std::size_t k = 0; k < before->steps.size(); ++k)
    EXPECT_TRUE(steps_equal(after->steps[k], before->steps[k])) << "step " << k;
  ASSERT_EQ(after->ground_truth.T_world_object.size(), before->ground_truth.T_world_object.size());
  for (std::size_t k = 0; k < before->ground_truth.T_world_object.size(); ++k)
    EXPECT_TRUE(
        bits_equal_pose(after->ground_truth.T_world_object[k], before->ground_truth.T_world_object[k]));
}

TEST_F(Results, CorruptPayloadNamesTheStep) {
  const std::string path = write_session("r.hsession", 3);
  ASSERT_TRUE(store_results(path, make_run("aaaa", 3, 0.0)).ok());
  raw_exec(path,
           "UPDATE results SET payload = '{\"format\": \"haptoscope.results.step.v1\", \"step\": 2}' "
           "WHERE step = 2");
  auto loaded = load_results(path, "bricpsf", "aaaa");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("step 2"), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("valid"), std::string::npos) << loaded.error().message;

  raw_exec(path, "UPDATE results SET payload = X'00FF' WHERE step = 1");
  loaded = load_results(path, "bricpsf", "aaaa");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("step 1"), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("expected TEXT"), std::string::npos) << loaded.error().message;

  raw_exec(path, "DELETE FROM results WHERE step = 1");
  loaded = load_results(path, "bricpsf", "aaaa");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("missing step 1"), std::string::npos) << loaded.error().message;
}

TEST_F(Results, NotASessionIsRefusedBeforeWriting) {
  const std::string path = file("plain.txt");
  std::ofstream(path) << "hello";
  Status s = store_results(path, make_run("aaaa", 1, 0.0));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("not an SQLite file"), std::string::npos) << s.error().message;
  s = store_results(file("missing.hsession"), make_run("aaaa", 1, 0.0));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("no such file"), std::string::npos) << s.error().message;
  EXPECT_FALSE(std::filesystem::exists(file("missing.hsession")));
}

TEST_F(Results, LockedSessionGivesAClearError) {
  const std::string path = write_session("r.hsession", 1);
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &other, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  Status s = store_results(path, make_run("aaaa", 1, 0.0));
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("locked"), std::string::npos) << s.error().message;
  EXPECT_TRUE(store_results(path, make_run("aaaa", 1, 0.0)).ok());
}

}  // namespace
}  // namespace haptoscope::session::test
