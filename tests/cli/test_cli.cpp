// End-to-end tests of the haptoscope executable: the flags users type and the errors they get.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/session/session_store.hpp"
#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using haptoscope::cli_test::CommandRun;

CommandRun run(const std::string& args) { return haptoscope::cli_test::run_haptoscope(args); }

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A 6 cm cube in millimetres, as a user's export would be.
    mesh_ = (dir_ / "cube_mm.obj").string();
    haptoscope::cli_test::write_box_obj(mesh_, 30.0, 30.0, 30.0);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  std::string mesh_;
};

TEST_F(CliTest, UnknownCommandAndFlagAreRejected) {
  CommandRun r = run("frobnicate");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown command"), std::string::npos) << r.output;
  r = run("record --mesh " + mesh_ + " --preset ground --out " + path("a.hsession") + " --bogus 3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown flag --bogus"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("a.hsession")));
}

TEST_F(CliTest, UnknownPresetNamesTheValidOnes) {
  CommandRun r =
      run("record --mesh " + mesh_ + " --units mm --preset lunar --steps 1 --out " + path("a.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("lunar"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("underwater"), std::string::npos) << r.output;
}

TEST_F(CliTest, MissingMeshIsNamed) {
  CommandRun r = run("record --mesh " + path("nope.stl") + " --preset ground --out " + path("a.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nope.stl"), std::string::npos) << r.output;
}

TEST_F(CliTest, BadNumbersAreRejected) {
  CommandRun r = run("record --mesh " + mesh_ + " --preset ground --steps many --out " + path("a.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--steps"), std::string::npos) << r.output;
  r = run("record --mesh " + mesh_ + " --preset ground --pose 1,2,3 --out " + path("a.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--pose"), std::string::npos) << r.output;
}

TEST_F(CliTest, UnwritableOutputFails) {
  CommandRun r =
      run("record --mesh " + mesh_ + " --units mm --preset ground --steps 1 --out /proc/nope/a.hsession");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/proc/nope/a.hsession"), std::string::npos) << r.output;
}

TEST_F(CliTest, RecordInfoExportRoundTrip) {
  const std::string out = path("cube.hsession");
  CommandRun r = run("record --mesh " + mesh_ +
                     " --units mm --preset ground --strategy wuc --steps 3 --seed 5 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("step   3/3"), std::string::npos) << r.output;

  // An existing output is never silently overwritten.
  r = run("record --mesh " + mesh_ + " --units mm --preset ground --steps 1 --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  auto still = haptoscope::session::read_session(out);
  ASSERT_TRUE(still.ok()) << still.error().message;
  EXPECT_EQ(still->steps.size(), 3u);

  r = run("session info " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["steps"], 3);
  EXPECT_EQ(j["preset"], "ground");
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(j["sensors"].size(), 6u);
  EXPECT_EQ(j["per_step"].size(), 3u);
  EXPECT_EQ(j["ground_truth"]["object"], "cube_mm");
  int contacts = 0;
  for (const auto& st : j["per_step"]) contacts += st["contact_points"].get<int>();
  EXPECT_GT(contacts, 0);

  const std::string ply = path("cloud.ply");
  r = run("session export " + out + " --step 2 --format ply --frame believed --out " + ply);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(ply);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "ply");
  std::string line;
  std::size_t vertices = 0;
  while (std::getline(in, line))
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
  EXPECT_EQ(static_cast<int>(vertices), contacts);

  r = run("session export " + out + " --step 9 --out " + path("c.pcd"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--step"), std::string::npos) << r.output;
}

TEST_F(CliTest, TrueFrameExportLiesOnTheObject) {
  const std::string out = path("cube.hsession");
  CommandRun r = run("record --mesh " + mesh_ +
                     " --units mm --preset underwater --steps 4 --seed 3 --pose 0,0,0,0,0,0 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string pcd = path("true.pcd");
  r = run("session export " + out + " --frame true --out " + pcd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The cube is axis-aligned at the origin: every true contact point lies on its surface
  // (|coordinate| = 3 cm on at least one axis) within the sensel noise (0.8-1 mm, 4 sigma).
  std::ifstream in(pcd);
  std::string line;
  bool data = false;
  int points = 0;
  while (std::getline(in, line)) {
    if (!data) {
      data = line == "DATA ascii";
      continue;
    }
    double x, y, z;
    int step;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %d", &x, &y, &z, &step), 4);
    const double outside = std::max({std::abs(x), std::abs(y), std::abs(z)});
    EXPECT_NEAR(outside, 0.03, 0.0045) << line;
    ++points;
  }
  EXPECT_GT(points, 0);
}

}  // namespace

namespace {

// The committed example sessions must stay readable by this build (sessions/README.md).
TEST(ExampleSessions, OpenAndSummarise) {
  int found = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HAPTOSCOPE_SOURCE_DIR) / "sessions")) {
    if (entry.path().extension() != ".hsession") continue;
    ++found;
    auto s = haptoscope::session::read_session(entry.path().string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_GE(s->steps.size(), 10u) << entry.path();
    EXPECT_TRUE(s->has_ground_truth) << entry.path();
    EXPECT_LT(fs::file_size(entry.path()), 2u * 1024 * 1024) << entry.path();
    CommandRun r = run("session info " + entry.path().string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_GE(found, 3);
}

}  // namespace
