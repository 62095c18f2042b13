// haptoscope annotate as a script would use it, on a copy of a committed (format 1) session.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_support.hpp"

namespace haptoscope::cli_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class CliAnnotate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_cli_annotate_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    session_ = copy("s.hsession");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string copy(const std::string& name) const {
    const fs::path p = dir_ / name;
    fs::copy_file(fs::path(HAPTOSCOPE_SOURCE_DIR) / "sessions" / "hex_nut_ground_wuc.hsession", p);
    return p.string();
  }
  json annotations(const std::string& path) const {
    CommandRun r = run_haptoscope_apart("annotate " + path + " --list --json", dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.output, nullptr, false);
  }
  // Steps labelled invalid.
  std::vector<int> invalid_steps(const std::string& path) const {
    std::vector<int> out;
    const json j = annotations(path);  // (not a temporary: the loop holds a reference into it)
    for (const auto& l : j["step_labels"])
      if (l["label"] == "invalid") out.push_back(l["step"].get<int>());
    return out;
  }
  fs::path dir_;
  std::string session_;
};

TEST_F(CliAnnotate, LabelsNotesBookmarksAndUndo) {
  CommandRun r =
      run_haptoscope("annotate " + session_ +
                     " --label-step 3=invalid --define-label step:bumpy=rough --label-step 4-6=bumpy "
                     "--note 'first session' --bookmark 2=start --label-image 0:0=edge");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("applied: label steps 4-6 bumpy"), std::string::npos) << r.output;
  json j = annotations(session_);
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["format"], "haptoscope.annotations.v1");
  EXPECT_EQ(j["step_labels"].size(), 4u);
  EXPECT_EQ(j["notes"][0]["step"], -1);
  EXPECT_EQ(j["notes"][0]["text"], "first session");
  EXPECT_EQ(j["bookmarks"][0]["name"], "start");
  EXPECT_EQ(j["image_labels"][0]["label"], "edge");

  // Edits run in the documented order (..., label-image, note, bookmark): undo the last two.
  r = run_haptoscope("annotate " + session_ + " --undo --undo");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("undone: bookmark step 2\nundone: set session note"), std::string::npos)
      << r.output;
  j = annotations(session_);
  EXPECT_TRUE(j["bookmarks"].empty());
  EXPECT_TRUE(j["notes"].empty());
  EXPECT_EQ(j["image_labels"].size(), 1u);
  r = run_haptoscope("annotate " + session_ + " --redo");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = annotations(session_);
  EXPECT_EQ(j["notes"].size(), 1u);
  EXPECT_TRUE(j["bookmarks"].empty());
  r = run_haptoscope("annotate " + session_ + " --history");
  EXPECT_NE(r.output.find("bookmark step 2  (undone: redo stack)"), std::string::npos) << r.output;
  // The session itself still reads and says it is format 2 now.
  r = run_haptoscope("session info " + session_);
  EXPECT_NE(r.output.find("format 2"), std::string::npos) << r.output;
}

TEST_F(CliAnnotate, InvalidBelowCountsContactPointsAsTheEngineDoes) {
  CommandRun r = run_haptoscope("annotate " + session_ + " --invalid-below 100000000");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(invalid_steps(session_).size(), 20u);  // no step has that many points
  ASSERT_EQ(run_haptoscope("annotate " + session_ + " --undo").exit_code, 0);
  EXPECT_TRUE(invalid_steps(session_).empty());

  // With every sensel of every pad masked no step has a contact point, so N = 1 labels all of them;
  // unmasked, only steps without any contact.
  ASSERT_EQ(run_haptoscope("annotate " + session_ + " --invalid-below 1").exit_code, 0);
  const std::size_t untouched = invalid_steps(session_).size();
  EXPECT_LT(untouched, 20u);
  std::string masks;
  for (int pad = 0; pad < 6; ++pad) masks += " --mask " + std::to_string(pad) + "=all";
  r = run_haptoscope("annotate " + session_ + masks + " --invalid-below 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(invalid_steps(session_).size(), 20u);
  EXPECT_EQ(annotations(session_)["sensel_masks"][0]["masked"].size(), 72u);  // 12 x 6 pad
}

TEST_F(CliAnnotate, ImportErrorsNameTheLineAndField) {
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << "{\n  \"format\": \"haptoscope.annotations.v1\",\n  \"step_labels\": [\n"
                        "    {\"step\": 1, \"label\": \"wobbly\"}\n  ]\n}\n";
  CommandRun r = run_haptoscope("annotate " + session_ + " --import " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.output.find(bad.string() + ":4:26: annotations.step_labels[0].label: \"wobbly\" is not a step label"),
      std::string::npos)
      << r.output;
  EXPECT_TRUE(annotations(session_)["step_labels"].empty());  // nothing imported

  const fs::path good = dir_ / "good.json";
  std::ofstream(good) << R"({"format": "haptoscope.annotations.v1",
    "labels": [{"kind": "step", "label": "wobbly"}],
    "step_labels": [{"step": 1, "label": "wobbly"}]})";
  r = run_haptoscope("annotate " + session_ + " --import " + good.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(annotations(session_)["step_labels"][0]["label"], "wobbly");
  ASSERT_EQ(run_haptoscope("annotate " + session_ + " --export " + (dir_ / "out.json").string()).exit_code,
            0);
  std::ifstream in(dir_ / "out.json");
  EXPECT_EQ(json::parse(in)["step_labels"][0]["step"], 1);
}

TEST_F(CliAnnotate, GroundTruthPoseObjectPropagationAndCopy) {
  CommandRun r = run_haptoscope("annotate " + session_ +
                                " --gt-object cuboid --gt-pose 5=0.01,0.02,0.03,0,0,1.5 --propagate");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  json j = annotations(session_);
  EXPECT_EQ(j["ground_truth"]["object"], "cuboid");
  ASSERT_EQ(j["ground_truth"]["poses"].size(), 15u);  // steps 5 ... 19
  EXPECT_EQ(j["ground_truth"]["poses"][0]["step"], 5);
  EXPECT_DOUBLE_EQ(j["ground_truth"]["poses"][14]["T_world_object"][3].get<double>(), 0.01);  // x translation

  const std::string other = copy("other.hsession");
  r = run_haptoscope("annotate " + other + " --copy-gt-from " + session_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  json o = annotations(other);
  EXPECT_EQ(o["ground_truth"]["object"], "cuboid");
  ASSERT_EQ(o["ground_truth"]["poses"].size(), 20u);  // recorded poses for 0-4, annotated for 5-19
  EXPECT_EQ(o["ground_truth"]["poses"][19]["T_world_object"],
            j["ground_truth"]["poses"][14]["T_world_object"]);
}

TEST_F(CliAnnotate, BadArgumentsAndHelp) {
  CommandRun r = run_haptoscope("annotate " + session_ + " --label-step 99=invalid");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--label-step: expected 0 ... 19, got 99"), std::string::npos) << r.output;
  r = run_haptoscope("annotate " + session_ + " --label-step 3=invalid --undo");
  EXPECT_EQ(r.exit_code, 2);
  r = run_haptoscope("annotate " + session_ + " --undo");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nothing to undo"), std::string::npos) << r.output;
  r = run_haptoscope("annotate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--invalid-below"), std::string::npos);
}

}  // namespace
}  // namespace haptoscope::cli_test
