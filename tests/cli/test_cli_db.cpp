// End-to-end tests of `haptoscope db build` and `haptoscope db info`.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using DbRun = haptoscope::cli_test::CommandRun;

DbRun run_db(const std::string& args) { return haptoscope::cli_test::run_haptoscope(args); }

void write_box(const fs::path& p, double hx, double hy, double hz) {
  haptoscope::cli_test::write_box_obj(p, hx, hy, hz);
}

class CliDbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_db_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    write_box(dir_ / "meshes" / "block.obj", 30, 20, 15);  // mm
    write_box(dir_ / "meshes" / "slab.obj", 40, 40, 5);
    std::ofstream(dir_ / "meshes" / "broken.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";  // bad index
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CliDbTest, BuildWithABrokenMeshBuildsTheOthersAndFails) {
  const std::string db = path("objects.hdb");
  DbRun r = run_db("db build " + path("meshes") + " --units mm --jobs 2 --out " + db);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("broken.obj"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAILED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 built"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("coverage"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(db));

  r = run_db("db info " + db + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.output;
  EXPECT_EQ(j["format_version"], 2);
  EXPECT_EQ(j["content_hash"].get<std::string>().size(), 64u);
  EXPECT_TRUE(j["params"].is_object());
  EXPECT_DOUBLE_EQ(j["params"]["feature_radius"].get<double>(), 0.010);
  ASSERT_EQ(j["objects"].size(), 2u);
  const auto& block = j["objects"][0];
  EXPECT_EQ(block["name"], "block");
  EXPECT_NEAR(block["extent_m"][0].get<double>(), 0.06, 1e-9);  // mm converted
  EXPECT_GT(block["fine_points"].get<int>(), 1000);
  EXPECT_EQ(block["features"], block["coarse_points"]);
  EXPECT_GE(block["coverage"].get<double>(), 0.98);
  EXPECT_GE(block["reachable"].get<double>(), 0.99);
  EXPECT_GE(block["coverage_of_reachable"].get<double>(), 0.98);
  EXPECT_FALSE(block["source"].get<std::string>().empty());
  EXPECT_EQ(j["objects"][1]["name"], "slab");

  // Fix the broken mesh: the two good objects are unchanged, the third is built, exit code 0.
  fs::copy_file(dir_ / "meshes" / "block.obj", dir_ / "meshes" / "broken.obj",
                fs::copy_options::overwrite_existing);
  r = run_db("db build " + path("meshes") + " --units mm --out " + db);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 built, 2 unchanged"), std::string::npos) << r.output;

  r = run_db("db info " + db);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("content hash"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 objects"), std::string::npos) << r.output;
}

TEST_F(CliDbTest, UsageErrorsAreNamed) {
  DbRun r = run_db("db build " + path("meshes"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  r = run_db("db build " + path("meshes") + " --jobs 0 --out " + path("a.hdb"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--jobs"), std::string::npos) << r.output;
  r = run_db("db info " + path("missing.hdb"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("missing.hdb"), std::string::npos) << r.output;
  std::ofstream(path("notes.hdb")) << "hello";
  r = run_db("db build " + path("meshes") + " --units mm --out " + path("notes.hdb"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("not a readable Haptoscope database"), std::string::npos) << r.output;
}

}  // namespace
