// Scripted interaction through the real OSMesa path (haptoscope-render --input, issue 5 §5): clicking
// a hypothesis row selects it (and clicking it again clears the selection); Play (the button or the
// space key) advances the step over idle frames; editing a parameter in the Parameters panel re-runs
// the recognition and its results arrive (new parameter hash in the recipe, a run stored in the
// session under that hash, which was not there before). The recipe written beside the PNG records
// the step, selection and parameters the image shows.

#include "core/session/results_store.hpp"
#include "tests/viewer/stored_run_key.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

// Renders `panel` at `step` after the script (none when empty) and returns the recipe beside the PNG.
nlohmann::json render_recipe(const fs::path& scratch, const std::string& panel, int step,
                             const nlohmann::json& script, const std::string& out, const std::string& size) {
  std::string input;
  if (!script.is_null()) {
    write_json(scratch / (out + ".script.json"), script);
    input = " --input " + (scratch / (out + ".script.json")).string();
  }
  auto r = render(session_args(scratch) + " --step " + std::to_string(step) + " --panel " + panel +
                  " --size " + size + input + " --out " + (scratch / (out + ".png")).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return nlohmann::json::object();
  return read_json(scratch / (out + ".json"));
}

bool images_differ(const fs::path& a, const fs::path& b) {
  const cv::Mat x = read_png(a), y = read_png(b);
  if (x.empty() || y.empty() || x.size() != y.size()) return true;
  cv::Mat diff;
  cv::absdiff(x, y, diff);
  return cv::countNonZero(diff.reshape(1)) > 0;
}

TEST(ViewerInteraction, ClickingAHypothesisRowSelectsItAndClickingAgainClearsIt) {
  const fs::path scratch = scratch_dir();
  const nlohmann::json none = render_recipe(scratch, "hypotheses", 2, nullptr, "none", "900x600");
  ASSERT_EQ(none["selected_hypothesis"], -1) << none.dump(2);

  const nlohmann::json first =
      render_recipe(scratch, "hypotheses", 2,
                    {{{"frames", 2}}, {{"click", "hypotheses.row.1"}}, {{"frames", 2}}}, "first", "900x600");
  const nlohmann::json second =
      render_recipe(scratch, "hypotheses", 2,
                    {{{"frames", 2}}, {{"click", "hypotheses.row.2"}}, {{"frames", 2}}}, "second", "900x600");
  ASSERT_TRUE(first["selected_hypothesis"].is_number_integer()) << first.dump(2);
  ASSERT_TRUE(second["selected_hypothesis"].is_number_integer()) << second.dump(2);
  EXPECT_NE(first["selected_hypothesis"], -1);
  EXPECT_NE(second["selected_hypothesis"], -1);
  EXPECT_NE(first["selected_hypothesis"], second["selected_hypothesis"]) << "rows 1 and 2 are two hypotheses";
  EXPECT_TRUE(images_differ(scratch / "none.png", scratch / "first.png"))
      << "the selected row is highlighted";

  const nlohmann::json toggled = render_recipe(scratch, "hypotheses", 2,
                                               {{{"frames", 2}},
                                                {{"click", "hypotheses.row.1"}},
                                                {{"frames", 2}},
                                                {{"click", "hypotheses.row.1"}},
                                                {{"frames", 2}}},
                                               "toggled", "900x600");
  EXPECT_EQ(toggled["selected_hypothesis"], -1) << toggled.dump(2);
  fs::remove_all(scratch);
}

TEST(ViewerInteraction, PlayAdvancesTheStepOverIdleFrames) {
  // The whole viewer: playback and the space key belong to the window, not to one panel alone.
  const fs::path scratch = scratch_dir();
  const nlohmann::json still =
      render_recipe(scratch, "window", 0, {{{"frames", 40}}}, "still", "1600x1000");  // idle, not playing
  ASSERT_EQ(still["step"], 0) << still.dump(2);

  // 2 steps/s at 60 frames/s: one step every 30 frames.
  const nlohmann::json clicked =
      render_recipe(scratch, "window", 0, {{{"frames", 2}}, {{"click", "timeline.play"}}, {{"frames", 40}}},
                    "clicked", "1600x1000");
  ASSERT_TRUE(clicked["step"].is_number_integer()) << clicked.dump(2);
  EXPECT_GE(clicked["step"].get<int>(), 1) << clicked.dump(2);
  EXPECT_TRUE(images_differ(scratch / "still.png", scratch / "clicked.png")) << "the slider shows the step";

  const nlohmann::json spaced = render_recipe(
      scratch, "window", 0, {{{"frames", 2}}, {{"key", "Space"}}, {{"frames", 40}}}, "spaced", "1600x1000");
  ASSERT_TRUE(spaced["step"].is_number_integer()) << spaced.dump(2);
  EXPECT_GE(spaced["step"].get<int>(), 1) << spaced.dump(2);
  fs::remove_all(scratch);
}

TEST(ViewerInteraction, EditingAParameterReRunsAndStoresTheNewResults) {
  const fs::path scratch = scratch_dir();
  const std::string session = (scratch / "box.hsession").string();
  const nlohmann::json before = render_recipe(scratch, "parameters", 0, nullptr, "before", "900x1400");
  ASSERT_EQ(before["params"]["num_triplets"], 4) << before.dump(2);  // kLightParams
  ASSERT_TRUE(before["params_hash"].is_string());

  // Click the value field (it selects its text), type 3, Enter commits the edit.
  const nlohmann::json after = render_recipe(scratch, "parameters", 0,
                                             {{{"frames", 2}},
                                              {{"click", "parameters.num_triplets"}},
                                              {{"key", "A"}, {"ctrl", true}},
                                              {{"text", "3"}},
                                              {{"key", "Enter"}},
                                              {{"frames", 3}}},
                                             "after", "900x1400");
  ASSERT_EQ(after["params"]["num_triplets"], 3) << after.dump(2);
  ASSERT_TRUE(after["params_hash"].is_string());
  EXPECT_NE(after["params_hash"], before["params_hash"]);

  // The re-run finished and its results arrived: a complete run under the new hash is in the session,
  // and there was none in the shared copy the scratch session came from.
  const std::string method = after["method"].get<std::string>();
  const std::string hash = stored_params_hash(session, after);  // the engine's key (effective parameters)
  auto untouched = session::load_results((data_dir() / "box.hsession").string(), method, hash);
  ASSERT_TRUE(untouched) << untouched.error().message;
  EXPECT_FALSE(untouched->has_value()) << "the shared session already had this run";
  auto stored = session::load_results(session, method, hash);
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_TRUE(stored->has_value()) << "no run stored under the new parameter hash " << hash;
  EXPECT_EQ((*stored)->steps.size(), 4u);
  EXPECT_TRUE(images_differ(scratch / "before.png", scratch / "after.png"));
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
