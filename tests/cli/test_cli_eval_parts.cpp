// `haptoscope eval --method parts` end to end (issue 6 "Experiments"): a cube and a cylinder (parts:
// the cube whole, the cylinder's two rims) built with --parts, one edge-following session of each, then
// eval as a user types it: the per-step JSON of every method plus the part fields, a floor on the part
// and object rates that a broken pipeline cannot pass, the runs stored in the sessions (a second eval
// is served from them, byte-identical; `run --method parts` reads the same stored run), determinism
// (fresh copies with --jobs 2 give the same figures), shards merged == the unsharded report, and the
// refusals (a database without parts, a bad --set value, an unknown --set name).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;
using haptoscope::cli_test::CommandRun;

namespace {

constexpr int kSteps = 10;

// A closed cylinder along z (mm), `n` side facets, outward wound.
void write_cylinder_obj(const fs::path& p, double r, double h, int n) {
  std::ofstream o(p);
  o.precision(17);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    o << "v " << r * std::cos(a) << " " << r * std::sin(a) << " " << -h / 2 << "\n";
    o << "v " << r * std::cos(a) << " " << r * std::sin(a) << " " << h / 2 << "\n";
  }
  o << "v 0 0 " << -h / 2 << "\nv 0 0 " << h / 2 << "\n";
  const int bottom = 2 * n + 1, top = 2 * n + 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int b0 = 2 * i + 1, t0 = 2 * i + 2, b1 = 2 * j + 1, t1 = 2 * j + 2;
    o << "f " << b0 << " " << b1 << " " << t1 << "\nf " << b0 << " " << t1 << " " << t0 << "\n";
    o << "f " << top << " " << t0 << " " << t1 << "\nf " << bottom << " " << b1 << " " << b0 << "\n";
  }
}

class CliEvalPartsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_eval_parts_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "cube.obj", 20, 20, 20);  // mm, a 4 cm cube
    write_cylinder_obj(dir_ / "meshes" / "cylinder.obj", 25, 60, 48);
    CommandRun c =
        run("db build " + (dir_ / "meshes").string() + " --units mm --quiet --parts --out " + db());
    ASSERT_EQ(c.exit_code, 0) << c.output << c.err;
    c = run("db build " + (dir_ / "meshes").string() + " --units mm --quiet --out " +
            (dir_ / "noparts.hdb").string());
    ASSERT_EQ(c.exit_code, 0) << c.output << c.err;
    for (const char* m : {"cube", "cylinder"}) {
      c = run(std::string("record --mesh ") + (dir_ / "meshes" / (std::string(m) + ".obj")).string() +
              " --units mm --preset ground --strategy edge-following --steps " + std::to_string(kSteps) +
              " --seed 3 --pose 0.01,-0.02,0.015,0.3,0.2,0.1 --quiet --out " +
              (dir_ / (std::string(m) + ".hsession")).string());
      ASSERT_EQ(c.exit_code, 0) << c.output << c.err;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static CommandRun run(const std::string& args) {
    return haptoscope::cli_test::run_haptoscope_apart(args, dir_);
  }
  static std::string db() { return (dir_ / "parts.hdb").string(); }

  // Fresh copies of the two sessions in `sub` (no stored results), as a space-separated list.
  static std::string fresh_sessions(const std::string& sub) {
    fs::create_directories(dir_ / sub);
    std::string list;
    for (const char* name : {"cube", "cylinder"}) {
      const fs::path to = dir_ / sub / (std::string(name) + ".hsession");
      fs::copy_file(dir_ / (std::string(name) + ".hsession"), to, fs::copy_options::overwrite_existing);
      if (!list.empty()) list += ' ';
      list += to.string();
    }
    return list;
  }

  // The JSON with every "time_ms" removed (wall times differ between two computations).
  static nlohmann::json without_times(nlohmann::json j) {
    for (auto& s : j["per_step"]) s.erase("time_ms");
    for (auto& r : j["runs_detail"])
      for (auto& s : r["steps"]) s.erase("time_ms");
    return j;
  }

  static fs::path dir_;
};

fs::path CliEvalPartsTest::dir_;

TEST_F(CliEvalPartsTest, PartRateAndObjectRateAboveAFloorAndStoredInTheSessions) {
  const std::string sessions = fresh_sessions("a");
  const CommandRun first =
      run("eval --db " + db() + " " + sessions + " --method parts --json --csv " + (dir_ / "a.csv").string());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("2 computed and stored"), std::string::npos) << first.err;
  const nlohmann::json j = nlohmann::json::parse(first.output);
  EXPECT_EQ(j["runs"].get<int>(), 2);
  EXPECT_EQ(j["method"].get<std::string>(), "parts");
  ASSERT_EQ(j["per_step"].size(), static_cast<std::size_t>(kSteps));
  for (const auto& s : j["per_step"]) {
    // The fixed interface of every method (issue 4 §3), then the part fields.
    for (const char* k : {"step", "recognition_rate", "pose_error_m", "pose_error_ci95_m", "position_error_m",
                          "orientation_error_rad", "time_ms", "part_recognition_rate", "part_correct_runs",
                          "part_id_rate", "part_pose_error_m"})
      EXPECT_TRUE(s.contains(k)) << "per_step lacks " << k;
    EXPECT_LE(s["part_recognition_rate"].get<double>(), s["part_id_rate"].get<double>())
        << "a correct part is also the right part by identity";
  }
  EXPECT_EQ(j["part_definition"]["top_k"].get<int>(), 5);

  // The floor (measured: the cube's part from step 0, 1.4 mm ADD-S at the end; the cylinder's rims lose
  // to the cube, docs/parts.md): the last step has a correct part in at least one of the two runs and the
  // cube run has its part within 5 mm and the cube top-1. Wrong frames (T_object_part, the ground
  // truth's pose) or a dead search give 0 %: the part must be within 1 cm of where it truly is.
  const auto& last = j["per_step"].back();
  EXPECT_GE(last["part_recognition_rate"].get<double>(), 0.5);
  EXPECT_GE(last["recognition_rate"].get<double>(), 0.5);
  EXPECT_LT(last["part_pose_error_m"].get<double>(), 0.005);
  const auto& cube = j["runs_detail"][0];
  ASSERT_EQ(cube["object"].get<std::string>(), "cube");
  int cube_part_steps = 0;
  for (const auto& s : cube["steps"]) cube_part_steps += s["part_correct"].get<bool>() ? 1 : 0;
  EXPECT_GE(cube_part_steps, kSteps / 2) << "steps of the cube run with the cube's part in the top 5";
  EXPECT_TRUE(cube["steps"].back()["correct"].get<bool>());

  std::ifstream csv(dir_ / "a.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",part_recognition_rate,part_correct_runs,part_id_rate,part_pose_error_m"),
            std::string::npos)
      << header;

  // A second eval is served from the sessions: nothing recomputed, the same bytes (stored times too).
  const CommandRun second = run("eval --db " + db() + " " + sessions + " --method parts --json");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.err.find("0 computed and stored in their sessions, 2 served"), std::string::npos)
      << second.err;
  EXPECT_EQ(second.output, first.output);
  // `run --method parts` reads the run eval stored (the same key).
  const CommandRun one =
      run("run " + (dir_ / "a" / "cube.hsession").string() + " --db " + db() + " --method parts");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.output.find("results: cached"), std::string::npos) << one.output;
  // Another parameter set is another stored run.
  const CommandRun other =
      run("eval --db " + db() + " " + sessions + " --method parts --set part_distinct_first=1");
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(other.err.find("2 computed and stored"), std::string::npos) << other.err;
}

TEST_F(CliEvalPartsTest, DeterministicOverFreshCopiesAndJobs) {
  const CommandRun a = run("eval --db " + db() + " " + fresh_sessions("d1") + " --method parts --json");
  const CommandRun b =
      run("eval --db " + db() + " " + fresh_sessions("d2") + " --method parts --json --jobs 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  nlohmann::json ja = without_times(nlohmann::json::parse(a.output));
  nlohmann::json jb = without_times(nlohmann::json::parse(b.output));
  // The session paths differ (d1/ vs d2/); everything else must not.
  for (auto* j : {&ja, &jb}) {
    (*j).erase("sessions");
    for (auto& r : (*j)["runs_detail"]) r.erase("session");
  }
  EXPECT_EQ(ja.dump(1), jb.dump(1));
}

TEST_F(CliEvalPartsTest, ShardsMergedEqualTheUnshardedReport) {
  const std::string sessions = fresh_sessions("s");
  const CommandRun whole = run("eval --db " + db() + " " + sessions + " --method parts --json");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  for (int i = 1; i <= 2; ++i) {
    const CommandRun shard = run("eval --db " + db() + " " + sessions + " --method parts --json --shard " +
                                 std::to_string(i) + "/2");
    ASSERT_EQ(shard.exit_code, 0) << shard.err;
    std::ofstream(dir_ / ("shard" + std::to_string(i) + ".json")) << shard.output;
  }
  const CommandRun merged = run("eval --merge " + (dir_ / "shard2.json").string() + " " +
                                (dir_ / "shard1.json").string() + " --json");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.output, whole.output);
}

TEST_F(CliEvalPartsTest, RefusalsNameTheProblem) {
  const std::string sessions = fresh_sessions("r");
  CommandRun c = run("eval --db " + (dir_ / "noparts.hdb").string() + " " + sessions + " --method parts");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--parts"), std::string::npos) << c.err;
  c = run("eval --db " + db() + " " + sessions + " --method parts --set part_normal_tolerance=-1");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("part_normal_tolerance"), std::string::npos) << c.err;
  c = run("eval --db " + db() + " " + sessions + " --method parts --set no_such_parameter=1");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("no_such_parameter"), std::string::npos) << c.err;
}

}  // namespace
