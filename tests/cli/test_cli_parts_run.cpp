// Recognition by parts from the command line (issue 6): `db build --parts`, the closed loop
// `record --strategy edge-following --db DB` (the recogniser's requests recorded in the step actions)
// and `run SESSION --db DB --method parts --json` (the schema of `run` plus per step the regions with
// their part matches, the request and the stage times), as a user types them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/session/session_store.hpp"
#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using haptoscope::cli_test::CommandRun;

// Light region filters, so that the test stays quick (applied on top of the parts defaults).
constexpr const char* kLight =
    " --set num_hypotheses=20 --set num_triplets=4 --set registrations_per_triplet=50 --set "
    "pruning_neighbours=300";
constexpr int kSteps = 8;

class CliPartsRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_parts_run_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "cube.obj", 40, 40, 40);  // mm
    haptoscope::cli_test::write_box_obj(dir_ / "meshes" / "slab.obj", 50, 40, 8);
    CommandRun r =
        run("db build " + (dir_ / "meshes").string() + " --units mm --quiet --parts --out " + db());
    ASSERT_EQ(r.exit_code, 0) << r.output << r.err;
    record_output_ =
        run("record --mesh " + (dir_ / "meshes" / "cube.obj").string() +
            " --units mm --preset ground --strategy edge-following --steps " + std::to_string(kSteps) +
            " --seed 3 --pose 0.01,-0.02,0.015,0.3,0.2,0.1 --db " + db() + " --out " + session());
    ASSERT_EQ(record_output_.exit_code, 0) << record_output_.output << record_output_.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static CommandRun run(const std::string& args) {
    return haptoscope::cli_test::run_haptoscope_apart(args, dir_);
  }
  static std::string db() { return (dir_ / "parts.hdb").string(); }
  static std::string session() { return (dir_ / "loop.hsession").string(); }

  static fs::path dir_;
  static CommandRun record_output_;
};

fs::path CliPartsRunTest::dir_;
CommandRun CliPartsRunTest::record_output_;

std::set<std::string> keys_of(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

void expect_superset(const std::set<std::string>& have, const std::set<std::string>& want, const char* what) {
  for (const std::string& k : want)
    EXPECT_TRUE(have.count(k)) << what << " lacks \"" << k << "\" of run's schema";
}

void expect_matrix(const nlohmann::json& m, const char* what) {
  ASSERT_TRUE(m.is_array()) << what;
  ASSERT_EQ(m.size(), 16u) << what;
  for (const auto& v : m) EXPECT_TRUE(v.is_number()) << what;
  EXPECT_DOUBLE_EQ(m[15].get<double>(), 1.0) << what << ": row-major 4x4 pose";
  EXPECT_DOUBLE_EQ(m[12].get<double>(), 0.0) << what;
}

TEST_F(CliPartsRunTest, RecordWithDbRecordsTheRecognisersRequests) {
  auto read = haptoscope::session::read_session(session());
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_EQ(read->steps.size(), static_cast<std::size_t>(kSteps));
  int requests = 0, explore = 0, go_to = 0;
  for (const auto& step : read->steps) {
    const std::size_t at = step.action.find("request=");
    if (at == std::string::npos) continue;
    ++requests;
    const std::string r = step.action.substr(at + 8);
    if (r.rfind("explore-region:", 0) == 0) {
      ++explore;
      const int region = std::stoi(r.substr(15));
      EXPECT_GE(region, 0) << step.action;
      // The follower obeys: it follows an edge (the asked region or, when that one has no unexplored
      // end, another), or approaches anew when the region is exhausted.
    } else {
      ASSERT_EQ(r.rfind("go-to-point:", 0), 0u)
          << "a request is explore-region or go-to-point: " << step.action;
      ++go_to;
      EXPECT_EQ(step.action.rfind("go-to-point", 0), 0u)
          << "a go-to-point request moves there: " << step.action;
    }
  }
  // Step 0 has no edges yet, so no region and no request; once the follower has seen an edge the
  // recogniser asks every step (a region to explore, or a point of a missing part).
  EXPECT_EQ(read->steps[0].action.find("request="), std::string::npos) << read->steps[0].action;
  EXPECT_GE(requests, kSteps / 2) << "requests recorded in the actions";
  EXPECT_EQ(explore + go_to, requests);
}

TEST_F(CliPartsRunTest, RunMethodPartsJsonHasRunsSchemaPlusRegionMatches) {
  const CommandRun whole = run("run " + session() + " --db " + db() + " --json" + std::string(kLight));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const CommandRun parts =
      run("run " + session() + " --db " + db() + " --method parts --json" + std::string(kLight));
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  const nlohmann::json w = nlohmann::json::parse(whole.output);
  const nlohmann::json p = nlohmann::json::parse(parts.output);

  // run's schema, level by level.
  expect_superset(keys_of(p), keys_of(w), "top level");
  EXPECT_EQ(p["method"], "parts");
  EXPECT_EQ(p["session"], session());
  EXPECT_TRUE(p["params"].is_object());
  EXPECT_EQ(p["params"]["num_triplets"], 4) << "--set reaches the region filters";
  EXPECT_TRUE(p["params_hash"].is_string());
  ASSERT_TRUE(p["ground_truth"].is_object());
  EXPECT_EQ(p["ground_truth"]["object"], "cube");
  expect_matrix(p["ground_truth"]["T_world_object"], "ground_truth.T_world_object");
  ASSERT_EQ(p["steps"].size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(w["steps"].size(), static_cast<std::size_t>(kSteps));
  std::set<std::string> whole_hyp_keys;
  for (const auto& s : w["steps"])
    for (const auto& h : s["hypotheses"]) whole_hyp_keys = keys_of(h);

  const std::set<std::string> statuses = {"new", "modified", "unchanged", "merged", "deleted"};
  int steps_with_matches = 0, hypotheses = 0;
  for (std::size_t k = 0; k < p["steps"].size(); ++k) {
    const auto& s = p["steps"][k];
    expect_superset(keys_of(s), keys_of(w["steps"][k]), "step");
    EXPECT_EQ(s["step"], static_cast<int>(k));
    EXPECT_TRUE(s["time_ms"].is_number());
    EXPECT_TRUE(s["valid"].is_boolean());
    for (const char* t : {"mapping", "regions", "filters", "fitting"})
      EXPECT_TRUE(s["times_ms"][t].is_number()) << t;
    ASSERT_TRUE(s["metrics"].is_object()) << "the session has ground truth";
    EXPECT_TRUE(s["metrics"]["true_rank"].is_number_integer());
    EXPECT_TRUE(s["metrics"]["correct"].is_boolean());
    EXPECT_TRUE(s["request"].is_null() || s["request"].get<std::string>().rfind("request=", 0) == 0)
        << s["request"];

    std::set<int> alive;
    bool any_matches = false;
    for (const auto& r : s["regions"]) {
      for (const char* key : {"id", "status", "points", "merged_from", "merged_into", "evolved", "overlap",
                              "quality", "recognised", "matches"})
        EXPECT_TRUE(r.contains(key)) << "region lacks " << key;
      EXPECT_TRUE(statuses.count(r["status"].get<std::string>())) << r["status"];
      if (r["status"] != "deleted") alive.insert(r["id"].get<int>());
      EXPECT_LE(r["matches"].size(), 5u);
      int rank = 0;
      double previous = std::numeric_limits<double>::infinity();
      for (const auto& m : r["matches"]) {
        any_matches = true;
        EXPECT_EQ(m["rank"], ++rank);
        const std::string part = m["part"], object = m["object"];
        EXPECT_EQ(part.substr(0, part.find('#')), object) << "a part is named object#index";
        EXPECT_EQ(part.substr(part.find('#') + 1), std::to_string(m["part_index"].get<int>()));
        EXPECT_TRUE(object == "cube" || object == "slab") << object;
        EXPECT_LE(m["weight"].get<double>(), previous + 1e-12) << "matches best first";
        previous = m["weight"].get<double>();
        expect_matrix(m["T_world_part"], "T_world_part");
      }
    }
    steps_with_matches += any_matches ? 1 : 0;
    int rank = 0;
    for (const auto& h : s["hypotheses"]) {
      ++hypotheses;
      expect_superset(keys_of(h), whole_hyp_keys, "hypothesis");
      EXPECT_EQ(h["rank"], ++rank);
      EXPECT_EQ(h["origin"], "part-fitting");
      expect_matrix(h["T_world_object"], "T_world_object");
      ASSERT_TRUE(h["parts"].is_array());
      EXPECT_GE(h["parts"].size(), 1u) << "an object hypothesis comes from at least one part match";
      for (const auto& f : h["parts"]) {
        EXPECT_TRUE(alive.count(f["region"].get<int>()))
            << "its region is alive at this step: " << f["region"];
        const std::string part = f["part"];
        EXPECT_EQ(part.substr(0, part.find('#')), h["object"].get<std::string>()) << "a part of its object";
        EXPECT_GT(f["errors"].get<double>(), 0.0);
        EXPECT_LE(f["errors"].get<double>(), 1.0) << "Eq 9.3 factor";
      }
    }
  }
  EXPECT_GE(steps_with_matches, kSteps / 2) << "regions get part matches once edges are seen";
  EXPECT_GT(hypotheses, 0) << "part fitting proposes objects";
}

// The JSON with every time field ("time_ms", "times_ms") removed: what a stored run must reproduce.
nlohmann::json without_times(nlohmann::json j) {
  for (auto& s : j["steps"]) {
    s.erase("time_ms");
    s.erase("times_ms");
  }
  return j;
}

// issue 4 §2 for parts: the first run stores its results in the session, a second identical command
// reads them back (same output apart from the time fields, nothing recomputed), a --set change is
// another key and is computed.
TEST_F(CliPartsRunTest, RunMethodPartsStoresItsResultsAndAReRunReadsThem) {
  const std::string copy = (dir_ / "stored.hsession").string();
  fs::copy_file(session(), copy, fs::copy_options::overwrite_existing);
  // The copy holds the runs the other tests stored; this parameter set is this test's own.
  const std::string cmd =
      "run " + copy + " --db " + db() + " --method parts" + std::string(kLight) + " --set d_thresh=0.0051";
  const CommandRun first = run(cmd + " --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("results: stored in " + copy + " (parts, params hash "), std::string::npos)
      << first.err;
  const CommandRun second = run(cmd + " --json");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.err.find("results: cached in " + copy), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("nothing recomputed"), std::string::npos) << second.err;
  const nlohmann::json a = nlohmann::json::parse(first.output), b = nlohmann::json::parse(second.output);
  EXPECT_EQ(without_times(a).dump(), without_times(b).dump()) << "the stored run reads back as computed";
  std::size_t matches = 0, hypotheses = 0;
  for (const auto& s : b["steps"]) {
    hypotheses += s["hypotheses"].size();
    for (const auto& r : s["regions"]) matches += r["matches"].size();
  }
  EXPECT_GT(matches, 0u) << "the comparison covers part matches";
  EXPECT_GT(hypotheses, 0u) << "and part-fitting hypotheses";
  // The stored step times are printed as measured: equal between the two runs, too.
  EXPECT_EQ(a["steps"][3]["time_ms"], b["steps"][3]["time_ms"]);

  // Text: the same table, ending with the cached note.
  const CommandRun text = run(cmd + " --top 2");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.output.find("results: cached in " + copy), std::string::npos) << text.output;

  // --set of a parts parameter: another key, computed and stored; the first key stays stored.
  const CommandRun changed = run(cmd + " --json --set part_normal_tolerance=0.3");
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_NE(changed.err.find("results: stored in"), std::string::npos) << changed.err;
  const CommandRun back = run(cmd + " --json");
  EXPECT_NE(back.err.find("results: cached in"), std::string::npos) << back.err;
}

TEST_F(CliPartsRunTest, TheRecordingsEdgeThresholdIsStoredAndRunUsesIt) {
  // record --edge-max-rise stores the follower's threshold in the session (format 3,
  // recording_params); run --method parts replays the edges with it unless --set gives another.
  const std::string rise = (dir_ / "rise.hsession").string();
  CommandRun r = run("record --mesh " + (dir_ / "meshes" / "cube.obj").string() +
                     " --units mm --preset ground --strategy edge-following --steps 6 --seed 3 "
                     "--pose 0.01,-0.02,0.015,0.3,0.2,0.1 --edge-max-rise 0.05 --out " +
                     rise);
  ASSERT_EQ(r.exit_code, 0) << r.output << r.err;
  r = run("session info " + rise + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.output);
  EXPECT_EQ(info["format_version"], 3);
  EXPECT_DOUBLE_EQ(info["recording_params"]["edge_max_rise"].get<double>(), 0.05);
  r = run("session info " + rise);
  EXPECT_NE(r.output.find("edge_max_rise=0.05"), std::string::npos) << r.output;

  const std::string cmd = "run " + rise + " --db " + db() + " --method parts" + std::string(kLight);
  const CommandRun recorded = run(cmd + " --json");
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  const nlohmann::json a = nlohmann::json::parse(recorded.output);
  EXPECT_DOUBLE_EQ(a["edges"]["part_edge_max_rise"].get<double>(), 0.05);
  EXPECT_EQ(a["edges"]["source"], "recording");
  EXPECT_NE(recorded.err.find("results: stored in"), std::string::npos) << recorded.err;
  // Giving the same value by hand is the same run (the key hashes the value used): served stored.
  const CommandRun same = run(cmd + " --json --set part_edge_max_rise=0.05");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(nlohmann::json::parse(same.output)["edges"]["source"], "set");
  EXPECT_NE(same.err.find("results: cached in"), std::string::npos) << same.err;
  // An explicit other value wins: another run, computed.
  const CommandRun off = run(cmd + " --json --set part_edge_max_rise=1");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const nlohmann::json b = nlohmann::json::parse(off.output);
  EXPECT_DOUBLE_EQ(b["edges"]["part_edge_max_rise"].get<double>(), 1.0);
  EXPECT_EQ(b["edges"]["source"], "set");
  EXPECT_NE(off.err.find("results: stored in"), std::string::npos) << off.err;
  // The text header says it too.
  const CommandRun text = run(cmd + " --top 1");
  EXPECT_NE(text.output.find("edges: part_edge_max_rise 0.05 (recording)"), std::string::npos) << text.output;
  // The suite's session was recorded without --edge-max-rise: it stores the follower's "off" (1).
  r = run("session info " + session() + " --json");
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.output)["recording_params"]["edge_max_rise"].get<double>(), 1.0);
}

TEST_F(CliPartsRunTest, EvalRunsMethodPartsToo) {
  // Refused before session 7; eval --method parts now runs (tests/cli/test_cli_eval_parts.cpp).
  const CommandRun r =
      run("eval --db " + db() + " --method parts " + session() + " --json" + std::string(kLight));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["method"].get<std::string>(), "parts");
  EXPECT_TRUE(j["per_step"][0].contains("part_recognition_rate"));
}

}  // namespace
