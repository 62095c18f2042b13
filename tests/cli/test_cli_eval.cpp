// End-to-end tests of `haptoscope eval`: three tiny recorded sessions (of different lengths) against a
// tiny database; JSON shape, CSV, cache reuse, shards merged == unsharded, --jobs 2 == --jobs 1, and
// the bad-input messages.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/session/session_store.hpp"
#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;
using haptoscope::cli_test::CommandRun;

namespace {

class CliEvalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_eval_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "box.obj", 30, 20, 15);  // mm
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "slab.obj", 40, 40, 5);
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "cube.obj", 20, 20, 20);
    const struct {
      const char* mesh;
      int steps, seed;
    } recordings[] = {{"box", 3, 5}, {"cube", 4, 6}, {"slab", 3, 7}};
    for (const auto& r : recordings) {
      CommandRun c = run(
          std::string("record --mesh ") + (dir_ / "meshes" / (std::string(r.mesh) + ".obj")).string() +
          " --units mm --preset ground --steps " + std::to_string(r.steps) + " --seed " +
          std::to_string(r.seed) + " --quiet --out " + (dir_ / (std::string(r.mesh) + ".hsession")).string());
      ASSERT_EQ(c.exit_code, 0) << c.output << c.err;
    }
    CommandRun c = run("db build " + (dir_ / "meshes").string() + " --units mm --quiet --out " +
                       (dir_ / "objects.hdb").string());
    ASSERT_EQ(c.exit_code, 0) << c.output << c.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static CommandRun run(const std::string& args) {
    return haptoscope::cli_test::run_haptoscope_apart(args, dir_);
  }

  // Fresh copies of the three sessions in `sub` (empty results tables), as a space-separated list.
  static std::string fresh_sessions(const std::string& sub) {
    fs::create_directories(dir_ / sub);
    std::string list;
    for (const char* name : {"box", "cube", "slab"}) {
      const fs::path to = dir_ / sub / (std::string(name) + ".hsession");
      fs::copy_file(dir_ / (std::string(name) + ".hsession"), to, fs::copy_options::overwrite_existing);
      if (!list.empty()) list += ' ';
      list += to.string();
    }
    return list;
  }

  static std::string db() { return (dir_ / "objects.hdb").string(); }
  static std::string file(const std::string& name) { return (dir_ / name).string(); }

  static std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  // The JSON with every "time_ms" removed (wall times differ between two computations).
  static nlohmann::json without_times(nlohmann::json j) {
    for (auto& s : j["per_step"]) s.erase("time_ms");
    for (auto& r : j["runs_detail"])
      for (auto& s : r["steps"]) s.erase("time_ms");
    return j;
  }

  static inline fs::path dir_;
};

constexpr const char* kFast = " --set num_triplets=5";  // a small RANSAC budget: a quick test

TEST_F(CliEvalTest, JsonShapeCsvAndSecondRunFromCache) {
  const std::string sessions = fresh_sessions("shape");
  CommandRun r = run("eval --db " + db() + " " + sessions + kFast + " --json --csv " + file("shape.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output << r.err;
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.output;
  EXPECT_EQ(j["runs"], 3);
  ASSERT_TRUE(j["per_step"].is_array());
  ASSERT_EQ(j["per_step"].size(), 4u);  // the longest session (cube) has 4 steps
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& s = j["per_step"][k];
    EXPECT_EQ(s["step"], static_cast<int>(k));
    for (const char* key : {"recognition_rate", "pose_error_m", "pose_error_ci95_m", "position_error_m",
                            "orientation_error_rad", "time_ms"})
      ASSERT_TRUE(s[key].is_number()) << key;
    EXPECT_GE(s["recognition_rate"].get<double>(), 0.0);
    EXPECT_LE(s["recognition_rate"].get<double>(), 1.0);
    EXPECT_LE(s["pose_error_m"].get<double>(), 0.04);
    EXPECT_EQ(s["runs"], k < 3 ? 3 : 1);  // box and slab have 3 steps
  }
  EXPECT_EQ(j["method"], "bricpsf");
  ASSERT_EQ(j["runs_detail"].size(), 3u);

  // The recognition rate counts the runs whose top-1 (as `haptoscope run` reports it) is the truth.
  int correct_at_2 = 0;
  for (const auto& d : j["runs_detail"]) {
    CommandRun one =
        run("run " + d["session"].get<std::string>() + " --db " + db() + kFast + " --json --top 1");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_NE(one.err.find("cached"), std::string::npos) << one.err;  // eval stored the run
    const auto rj = nlohmann::json::parse(one.output);
    const auto& hyps = rj["steps"][2]["hypotheses"];
    const bool top1_true = !hyps.empty() && hyps[0]["object"] == rj["ground_truth"]["object"];
    EXPECT_EQ(d["steps"][2]["correct"].get<bool>(), top1_true) << d["session"];
    correct_at_2 += top1_true ? 1 : 0;
  }
  EXPECT_DOUBLE_EQ(j["per_step"][2]["recognition_rate"].get<double>(), correct_at_2 / 3.0);

  // CSV: header and one row per step, the same figures.
  std::istringstream csv(read_text(file("shape.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "step,runs,correct_runs,recognition_rate,pose_error_m,pose_error_ci95_m,position_error_m,"
            "orientation_error_rad,time_ms,symmetric_pose_error_m,symmetric_pose_error_ci95_m");
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 11u) << line;
    EXPECT_EQ(std::stoi(cells[0]), rows);
    EXPECT_NEAR(std::stod(cells[3]), j["per_step"][rows]["recognition_rate"].get<double>(), 1e-8);
    EXPECT_NEAR(std::stod(cells[4]), j["per_step"][rows]["pose_error_m"].get<double>(), 1e-10);
    ++rows;
  }
  EXPECT_EQ(rows, 4);

  // Second eval: every session served from its results table, the same report (stored step times).
  CommandRun again = run("eval --db " + db() + " " + sessions + kFast + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 computed and stored in their sessions, 3 served from the sessions' cache"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(again.output, r.output);

  // The default output is a table.
  CommandRun text = run("eval --db " + db() + " " + sessions + kFast);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.output.find("recognised"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("3 runs, method bricpsf"), std::string::npos) << text.output;
}

TEST_F(CliEvalTest, ShardsMergedEqualTheUnshardedRun) {
  const std::string sessions = fresh_sessions("whole");
  CommandRun whole = run("eval --db " + db() + " " + sessions + kFast + " --json --csv " + file("whole.csv"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  // Shards computed on fresh copies: the same values but their own step times.
  const std::string fresh = fresh_sessions("sharded");
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = file(std::string("fresh_shard") + shard[0] + ".json");
    CommandRun s = run("eval --db " + db() + " " + fresh + kFast + " --json --shard " + shard);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    std::ofstream(out) << s.output;
  }
  CommandRun merged_fresh =
      run("eval --merge " + file("fresh_shard2.json") + " " + file("fresh_shard1.json") + " --json");
  ASSERT_EQ(merged_fresh.exit_code, 0) << merged_fresh.err;
  auto a = nlohmann::json::parse(whole.output), b = nlohmann::json::parse(merged_fresh.output);
  for (auto& d : b["runs_detail"]) {  // the fresh copies live in another folder
    std::string p = d["session"];
    p.replace(p.find("/sharded/"), 9, "/whole/");
    d["session"] = p;
  }
  b["sessions"] = a["sessions"];
  EXPECT_EQ(without_times(a), without_times(b));

  // Shards of the very same session files (served from their caches, so the same times):
  // the merged report is byte-identical to the unsharded one, and so is its CSV.
  CommandRun one = run("eval --db " + db() + " " + sessions + kFast + " --json --shard 1/2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto one_json = nlohmann::json::parse(one.output, nullptr, false);
  ASSERT_TRUE(one_json.is_object());
  EXPECT_EQ(one_json["runs"], 2);  // positions 0 and 2
  EXPECT_EQ(one_json["shard"]["index"], 1);
  std::ofstream(file("shard1.json")) << one.output;
  CommandRun two = run("eval --db " + db() + " " + sessions + kFast + " --json --shard 2/2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  std::ofstream(file("shard2.json")) << two.output;
  CommandRun merged = run("eval --merge " + file("shard1.json") + " " + file("shard2.json") +
                          " --json --csv " + file("merged.csv"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.output, whole.output);
  EXPECT_EQ(read_text(file("merged.csv")), read_text(file("whole.csv")));
  EXPECT_FALSE(read_text(file("merged.csv")).empty());

  // Merge refusals name the file.
  auto other = nlohmann::json::parse(two.output);
  other["params_hash"] = "0000000000000000";
  std::ofstream(file("other.json")) << other.dump();
  CommandRun bad = run("eval --merge " + file("shard1.json") + " " + file("other.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("other.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("params_hash"), std::string::npos) << bad.err;
  bad = run("eval --merge " + file("shard1.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("shard 2/2 is missing"), std::string::npos) << bad.err;
  bad = run("eval --merge " + file("shard1.json") + " " + file("shard1.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("also given as"), std::string::npos) << bad.err;
  bad = run("eval --merge " + file("shape.csv"));
  EXPECT_EQ(bad.exit_code, 2);
  bad = run("eval --merge " + file("shard1.json") + " --db " + db());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--db"), std::string::npos) << bad.err;
}

TEST_F(CliEvalTest, TwoJobsGiveTheSameResultsAsOne) {
  CommandRun one = run("eval --db " + db() + " " + fresh_sessions("jobs1") + kFast + " --json --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  CommandRun two = run("eval --db " + db() + " " + fresh_sessions("jobs2") + kFast + " --json --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.err.find("2 jobs"), std::string::npos) << two.err;
  EXPECT_NE(two.err.find("3 computed"), std::string::npos) << two.err;
  auto a = without_times(nlohmann::json::parse(one.output)),
       b = without_times(nlohmann::json::parse(two.output));
  for (auto& d : b["runs_detail"]) {
    std::string p = d["session"];
    p.replace(p.find("/jobs2/"), 7, "/jobs1/");
    d["session"] = p;
  }
  b["sessions"] = a["sessions"];
  EXPECT_EQ(a, b);
  ASSERT_EQ(b["runs_detail"].size(), 3u);  // in list order, whatever order the workers finished in
  EXPECT_NE(b["runs_detail"][0]["session"].get<std::string>().find("box"), std::string::npos);
  EXPECT_NE(b["runs_detail"][2]["session"].get<std::string>().find("slab"), std::string::npos);
}

TEST_F(CliEvalTest, BadInputIsNamed) {
  const std::string sessions = fresh_sessions("bad");
  CommandRun r = run("eval --db " + db() + " " + sessions + " " + file("nope.hsession"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.hsession"), std::string::npos) << r.err;
  r = run("eval --db " + file("nope.hdb") + " " + sessions);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.hdb"), std::string::npos) << r.err;
  r = run("eval " + sessions);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--db"), std::string::npos) << r.err;
  r = run("eval --db " + db());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SESSION"), std::string::npos) << r.err;
  r = run("eval --db " + db() + " " + sessions + " --set bogus=1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  r = run("eval --db " + db() + " " + sessions + " --set psi=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[0, 1]"), std::string::npos) << r.err;
  for (const char* shard : {"3/2", "0/2", "a/b", "2"}) {
    r = run("eval --db " + db() + " " + sessions + " --shard " + shard);
    EXPECT_EQ(r.exit_code, 2) << shard;
    EXPECT_NE(r.err.find("--shard: expected i/n"), std::string::npos) << r.err;
  }
  r = run("eval --db " + db() + " " + sessions + " --jobs 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
  r = run("eval --db " + db() + " " + sessions + " --method magic");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bricpsf-movable"), std::string::npos) << r.err;

  // A session without ground truth (the measurements of box, no truth): named, nothing runs.
  auto box = haptoscope::session::read_session(dir_ / "box.hsession");
  ASSERT_TRUE(box.ok()) << box.error().message;
  const std::string blind = file("blind.hsession");
  auto writer = haptoscope::session::SessionWriter::create(blind, box->metadata, box->sensors, "", "", true);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  for (const auto& step : box->steps) ASSERT_TRUE((*writer)->append_step(step).ok());
  ASSERT_TRUE((*writer)->close().ok());
  r = run("eval --db " + db() + " " + sessions + " " + blind);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("without ground truth"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("blind.hsession"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[1/"), std::string::npos) << "no session may run: " << r.err;
}

}  // namespace
