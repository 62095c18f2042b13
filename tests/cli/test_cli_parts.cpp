// The recognition-by-parts commands as a user types them: record --strategy edge-following, then
// features edges (figures and cumulative edges) and the errors of features edges / rank.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using haptoscope::cli_test::CommandRun;
CommandRun run(const std::string& args) { return haptoscope::cli_test::run_haptoscope(args); }

class CliPartsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_parts_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    mesh_ = (dir_ / "cube_mm.obj").string();
    haptoscope::cli_test::write_box_obj(mesh_, 40.0, 40.0, 40.0);  // 8 cm cube in millimetres
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
  std::string mesh_;
};

TEST_F(CliPartsTest, EdgeFollowingRecordThenEdgeFigures) {
  const std::string session = path("ef.hsession");
  CommandRun r =
      run("record --mesh " + mesh_ + " --units mm --preset ground --strategy edge-following --steps 12 " +
          "--seed 3 --pose 0,0,0,0.3,0.2,0.1 --out " + session);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("edge-following"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cumulative edges"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("follow-edge"), std::string::npos) << r.output;

  r = run("features edges --session " + session + " --out " + path("figs") + " --per-figure 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("figs/edges_0.png")));
  EXPECT_TRUE(fs::exists(path("figs/edges_2.png")));  // 12 images, 5 per figure
  EXPECT_FALSE(fs::exists(path("figs/edges_3.png")));
  EXPECT_NE(r.output.find("cumulative edges:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("edge 0:"), std::string::npos) << r.output;
}

TEST_F(CliPartsTest, EdgeMaxRiseRecordsAndIsChecked) {
  // The follower's contact-periphery test (docs/parts.md "Session 8"): a cube's edges are flat faces
  // ending at edges, so the follower still finds and follows them; out-of-range values are refused.
  const std::string session = path("rise.hsession");
  CommandRun r =
      run("record --mesh " + mesh_ + " --units mm --preset ground --strategy edge-following --steps 8 " +
          "--seed 3 --pose 0,0,0,0.3,0.2,0.1 --edge-max-rise 0.05 --out " + session);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("follow-edge"), std::string::npos) << r.output;
  for (const char* bad : {"2", "-0.1", "abc"}) {
    r = run("record --mesh " + mesh_ + " --units mm --preset ground --strategy edge-following --steps 2 " +
            "--edge-max-rise " + bad + " --out " + path("bad.hsession"));
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.output.find("edge-max-rise"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("bad.hsession"))) << bad;
  }
}

TEST_F(CliPartsTest, BadInputIsNamed) {
  CommandRun r = run("record --mesh " + mesh_ + " --units mm --preset ground --strategy crawl --out " +
                     path("a.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("edge-following"), std::string::npos) << r.output;
  r = run("record --mesh " + mesh_ +
          " --units mm --preset movable --strategy edge-following --steps 2 --out " + path("m.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("movable"), std::string::npos) << r.output;
  r = run("features edges --session " + path("missing.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("missing.hsession"), std::string::npos) << r.output;
  r = run("features edges");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--session"), std::string::npos) << r.output;
  r = run("features rank --session " + path("x.hsession"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--db"), std::string::npos) << r.output;
}

}  // namespace
