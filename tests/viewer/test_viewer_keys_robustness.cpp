// The viewer's keyboard and playback as a user drives them (scripted ImGui input through the real
// OSMesa path): left/right step, Home/End, loop; and robustness (issue 5 §4): tiny window sizes and a
// burst of parameter edits do not crash, every panel still renders.

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

// The step the whole viewer shows after `script` (starting at `step`), from the recipe beside the PNG.
int step_after(const fs::path& scratch, int step, const nlohmann::json& script, const std::string& name) {
  write_json(scratch / (name + ".script.json"), script);
  auto r =
      render(session_args(scratch) + " --step " + std::to_string(step) + " --size 1200x800 --input " +
             (scratch / (name + ".script.json")).string() + " --out " + (scratch / (name + ".png")).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return -1;
  return read_json(scratch / (name + ".json"))["step"].get<int>();
}

TEST(ViewerKeys, ArrowsStepHomeAndEndGoToTheFirstAndLastStep) {
  const fs::path scratch = scratch_dir();  // the box session has steps 0..3
  const nlohmann::json idle = {{"frames", 2}};
  EXPECT_EQ(step_after(scratch, 1, {idle, {{"key", "Right"}}, {{"key", "Right"}}}, "right"), 3);
  EXPECT_EQ(step_after(scratch, 3, {idle, {{"key", "Right"}}}, "past"), 3) << "clamped at the last step";
  EXPECT_EQ(step_after(scratch, 2, {idle, {{"key", "Left"}}}, "left"), 1);
  EXPECT_EQ(step_after(scratch, 0, {idle, {{"key", "Left"}}}, "before"), 0) << "clamped at step 0";
  EXPECT_EQ(step_after(scratch, 2, {idle, {{"key", "Home"}}}, "home"), 0);
  EXPECT_EQ(step_after(scratch, 1, {idle, {{"key", "End"}}}, "end"), 3);
  fs::remove_all(scratch);
}

TEST(ViewerKeys, PlaybackStopsAtTheLastStepUnlessLoopIsOn) {
  const fs::path scratch = scratch_dir();
  // From step 2 at 2 steps/s (60 frames/s): step 3 after 30 frames, then the end: 90 frames.
  EXPECT_EQ(step_after(scratch, 2, {{{"frames", 2}}, {{"key", "Space"}}, {{"frames", 90}}}, "once"), 3);
  // With loop on, playback goes past the last step to 0 and on: 90 frames from 2 are 3 steps (2, 3, 0, 1).
  EXPECT_EQ(step_after(scratch, 2,
                       {{{"frames", 2}}, {{"click", "timeline.loop"}}, {{"key", "Space"}}, {{"frames", 90}}},
                       "looped"),
            1);
  fs::remove_all(scratch);
}

TEST(ViewerRobustness, TinySizesRenderEveryPanel) {
  const fs::path scratch = scratch_dir();
  std::vector<std::string> panels = {"window"};
  auto help = run_command(std::string(HAPTOSCOPE_RENDER_EXE) + " render --help");
  const auto at = help.output.find("panels: window");
  ASSERT_NE(at, std::string::npos) << help.output;
  std::stringstream names(help.output.substr(at + 15));
  for (std::string name; std::getline(names, name, ',');) {
    name.erase(0, name.find_first_not_of(" \n"));
    name.erase(name.find_last_not_of(" \n") + 1);
    if (!name.empty()) panels.push_back(name);
  }
  ASSERT_GT(panels.size(), 8u) << help.output;
  for (const std::string size : {"16x16", "50x40"})
    for (const std::string& panel : panels) {
      if (size == "16x16" && panel != "window") continue;  // the whole viewer at 16x16, every panel at 50x40
      const fs::path out = scratch / (panel + "_" + size + ".png");
      auto r = render(session_args(scratch) + " --step 2 --panel " + panel + " --size " + size + " --out " +
                      out.string());
      EXPECT_EQ(r.exit_code, 0) << panel << " at " << size << ": " << r.output;
      const cv::Mat image = read_png(out);
      EXPECT_EQ(image.cols, std::stoi(size.substr(0, 2))) << panel;
      EXPECT_EQ(image.rows, std::stoi(size.substr(3))) << panel;
    }
  fs::remove_all(scratch);
}

TEST(ViewerRobustness, ABurstOfParameterEditsEndsOnTheLastValue) {
  const fs::path scratch = scratch_dir();
  // Five edits of one parameter in a row, each committed with Enter (each cancels the running engine
  // and restarts it; the headless provider lets each run finish before the next frame).
  nlohmann::json script = {{{"frames", 2}}};
  for (const char* value : {"2", "3", "5", "2", "3"}) {
    script.push_back({{"click", "parameters.num_triplets"}});
    script.push_back({{"key", "A"}, {"ctrl", true}});
    script.push_back({{"text", value}});
    script.push_back({{"key", "Enter"}});
  }
  script.push_back({{"frames", 2}});
  write_json(scratch / "burst.json", script);
  auto r = render(session_args(scratch) + " --step 1 --panel parameters --size 900x1400 --input " +
                  (scratch / "burst.json").string() + " --out " + (scratch / "burst.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json drawn = read_json(fs::path(scratch / "burst.png").replace_extension(".json"));
  EXPECT_EQ(drawn["params"]["num_triplets"], 3) << drawn.dump(2);
  // And the other panels draw the results of the last run.
  auto window = figure((fs::path(scratch / "burst.png").replace_extension(".json")).string() + " --out " +
                       (scratch / "window.png").string());
  EXPECT_EQ(window.exit_code, 0) << window.output;
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
