// End-to-end tests of `haptoscope run`: a tiny recorded session against a tiny database.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/session/session_store.hpp"
#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

// stdout and stderr apart (--json must print pure JSON on stdout).
struct RunOutput {
  int exit_code = -1;
  std::string out, err;
};

class CliRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_run_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    write_box(dir_ / "meshes" / "box.obj", 30, 20, 15);  // mm
    write_box(dir_ / "meshes" / "slab.obj", 40, 40, 5);
    write_box(dir_ / "meshes" / "cube.obj", 20, 20, 20);
    RunOutput r = run("record --mesh " + (dir_ / "meshes" / "box.obj").string() +
                      " --units mm --preset ground --steps 3 --seed 5 --quiet --out " +
                      (dir_ / "box.hsession").string());
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    r = run("db build " + (dir_ / "meshes").string() + " --units mm --quiet --out " +
            (dir_ / "objects.hdb").string());
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {  // a fresh copy: the results table starts empty
    session_ =
        (dir_ / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".hsession"))
            .string();
    fs::copy_file(dir_ / "box.hsession", session_, fs::copy_options::overwrite_existing);
    db_ = (dir_ / "objects.hdb").string();
  }

  static void write_box(const fs::path& p, double hx, double hy, double hz) {
    haptoscope::cli_test::write_box_obj(p, hx, hy, hz);
  }

  static RunOutput run(const std::string& args) {
    const auto r = haptoscope::cli_test::run_haptoscope_apart(args, dir_);
    return RunOutput{r.exit_code, r.output, r.err};
  }

  static inline fs::path dir_;
  std::string session_, db_;
};

void expect_matrix(const nlohmann::json& m) {
  ASSERT_TRUE(m.is_array());
  ASSERT_EQ(m.size(), 16u);
  for (const auto& v : m) EXPECT_TRUE(v.is_number_float() || v.is_number_integer());
}

TEST_F(CliRunTest, JsonSchemaStoredAndServedFromCache) {
  RunOutput r = run("run " + session_ + " --db " + db_ + " --json --set num_triplets=5");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["session"], session_);
  EXPECT_EQ(j["method"], "bricpsf");  // static session: the default method
  ASSERT_TRUE(j["params"].is_object());
  EXPECT_EQ(j["params"]["num_triplets"], 5);
  EXPECT_DOUBLE_EQ(j["params"]["psi"].get<double>(), 0.8);
  ASSERT_TRUE(j["params_hash"].is_string());
  EXPECT_EQ(j["params_hash"].get<std::string>().size(), 16u);
  ASSERT_TRUE(j["steps"].is_array());
  ASSERT_EQ(j["steps"].size(), 3u);
  bool any_hypothesis = false;
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& s = j["steps"][k];
    EXPECT_EQ(s["step"], static_cast<int>(k));
    EXPECT_TRUE(s["time_ms"].is_number());
    EXPECT_TRUE(s["valid"].is_boolean());
    ASSERT_TRUE(s["hypotheses"].is_array());
    int rank = 0;
    for (const auto& h : s["hypotheses"]) {
      any_hypothesis = true;
      EXPECT_EQ(h["rank"], ++rank);
      EXPECT_TRUE(h["id"].is_number_integer());
      ASSERT_TRUE(h["object"].is_string());
      const std::string object = h["object"];
      EXPECT_TRUE(object == "box" || object == "slab" || object == "cube") << object;
      EXPECT_TRUE(h["weight"].is_number());
      expect_matrix(h["T_world_object"]);
      EXPECT_TRUE(h["origin"] == "ransac" || h["origin"] == "evolved");
    }
  }
  EXPECT_TRUE(any_hypothesis);
  ASSERT_TRUE(j["ground_truth"].is_object());
  EXPECT_EQ(j["ground_truth"]["object"], "box");
  expect_matrix(j["ground_truth"]["T_world_object"]);
  EXPECT_NE(r.err.find("results: stored"), std::string::npos) << r.err;

  // The session still reads and its measurements are there; the second run is served from cache.
  auto session = haptoscope::session::read_session(session_);
  ASSERT_TRUE(session.ok()) << session.error().message;
  EXPECT_EQ(session->steps.size(), 3u);
  RunOutput again = run("run " + session_ + " --db " + db_ + " --json --set num_triplets=5");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("cached"), std::string::npos) << again.err;
  const auto j2 = nlohmann::json::parse(again.out, nullptr, false);
  ASSERT_TRUE(j2.is_object());
  EXPECT_EQ(j2["steps"], j["steps"]);  // identical, including the stored step times

  // Text mode: per-step lines and the cache note; --top limits the JSON hypotheses.
  RunOutput text = run("run " + session_ + " --db " + db_ + " --set num_triplets=5");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("top-1 object"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("pose err (mm)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("results: cached"), std::string::npos) << text.out;
  RunOutput top = run("run " + session_ + " --db " + db_ + " --set num_triplets=5 --json --top 1");
  ASSERT_EQ(top.exit_code, 0) << top.err;
  const auto j3 = nlohmann::json::parse(top.out, nullptr, false);
  for (const auto& s : j3["steps"]) EXPECT_LE(s["hypotheses"].size(), 1u);
}

TEST_F(CliRunTest, BadParametersAreNamed) {
  RunOutput r = run("run " + session_ + " --db " + db_ + " --set bad=1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown parameter"), std::string::npos) << r.err;

  r = run("run " + session_ + " --db " + db_ + " --set psi=2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("psi"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[0, 1]"), std::string::npos) << r.err;

  r = run("run " + session_ + " --db " + db_ + " --set num_hypotheses=0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("num_hypotheses"), std::string::npos) << r.err;

  r = run("run " + session_ + " --db " + db_ + " --set feature_radius=0.02");  // not what the DB holds
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("feature_radius"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.01"), std::string::npos) << r.err;

  const fs::path params = fs::path(session_).replace_extension(".json");
  std::ofstream(params) << "{\"lambda\": -1}";
  r = run("run " + session_ + " --db " + db_ + " --params " + params.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("lambda"), std::string::npos) << r.err;
}

TEST_F(CliRunTest, MissingInputsAndUnknownMethodFail) {
  RunOutput r = run("run " + session_ + " --db " + (dir_ / "nope.hdb").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nope.hdb"), std::string::npos) << r.err;
  r = run("run " + (dir_ / "nope.hsession").string() + " --db " + db_);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nope.hsession"), std::string::npos) << r.err;
  r = run("run " + session_ + " --db " + db_ + " --method magic");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bricpsf-movable"), std::string::npos) << r.err;
  r = run("run " + session_);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--db"), std::string::npos) << r.err;
}

}  // namespace
