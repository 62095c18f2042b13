// A 3-D view must show what changed between frames of one headless session (scripted input): a
// stale image after a change is the bug this guards against (it matters for any reuse of the last
// render, e.g. a view cache). Each case changes something between frames and compares the 3-D Scene's
// pixels with a render that started in the changed state. The changed state must also differ clearly
// from the start state (else the comparison could not tell a stale image from a fresh one).
// A step change is not among the cases: a render started at step k fits the camera to step k's
// cloud, so stepping there from k-1 (camera kept) is not comparable pixel for pixel.

#include "tests/viewer/golden_compare.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

// The 3-D Scene's view in a render of the whole window (its rect from the scene's settings recorded in
// `recipe_png`'s recipe, the same layout in every render here).
cv::Mat scene_view(const fs::path& png, const fs::path& recipe_png) {
  const nlohmann::json recipe = read_json(fs::path(recipe_png).replace_extension(".json"));
  const cv::Mat image = read_png(png);
  const nlohmann::json* rect = nullptr;
  for (const auto& p : recipe["panel_settings"].items())
    if (p.key() == "scene" && p.value().contains("view_rect")) rect = &p.value()["view_rect"];
  if (!rect || image.empty()) {
    ADD_FAILURE() << "no scene view_rect in the recipe of " << png;
    return {};
  }
  const cv::Rect r(static_cast<int>((*rect)[0].get<float>()), static_cast<int>((*rect)[1].get<float>()),
                   static_cast<int>((*rect)[2].get<float>()), static_cast<int>((*rect)[3].get<float>()));
  return image(r & cv::Rect(0, 0, image.cols, image.rows)).clone();
}

struct Renders {
  cv::Mat start, scripted, reference;
};

// Whole window at `step` (+ the script), and the reference render (`reference_args`).
Renders render_three(const fs::path& scratch, int step, const nlohmann::json& script,
                     const std::string& reference_args) {
  Renders r;
  const std::string common = session_args(scratch) + " --size 1200x800";
  const auto start =
      render(common + " --step " + std::to_string(step) + " --out " + (scratch / "start.png").string());
  EXPECT_EQ(start.exit_code, 0) << start.output;
  write_json(scratch / "script.json", script);
  const auto scripted =
      render(common + " --step " + std::to_string(step) + " --input " + (scratch / "script.json").string() +
             " --out " + (scratch / "scripted.png").string());
  EXPECT_EQ(scripted.exit_code, 0) << scripted.output;
  const auto reference =
      render(common + " " + reference_args + " --out " + (scratch / "reference.png").string());
  EXPECT_EQ(reference.exit_code, 0) << reference.output;
  if (start.exit_code || scripted.exit_code || reference.exit_code) return r;
  r.start = scene_view(scratch / "start.png", scratch / "start.png");
  r.scripted = scene_view(scratch / "scripted.png", scratch / "start.png");
  r.reference = scene_view(scratch / "reference.png", scratch / "start.png");
  return r;
}

void expect_fresh(const Renders& r) {
  ASSERT_FALSE(r.start.empty());
  const GoldenBudget budget;
  const GoldenComparison moved = compare_to_golden(r.reference, r.start, budget);
  ASSERT_TRUE(moved.same_size);
  EXPECT_GT(moved.fraction(), 0.002) << "the change does not show in the 3-D Scene: the case cannot fail";
  const GoldenComparison fresh = compare_to_golden(r.scripted, r.reference, budget);
  EXPECT_TRUE(fresh.within(budget)) << fresh.differing << " of " << fresh.total
                                    << " pixels differ from a render started in the changed state";
  const GoldenComparison stale = compare_to_golden(r.scripted, r.start, budget);
  EXPECT_FALSE(stale.within(budget)) << "the 3-D Scene still shows the state before the change";
}

TEST(ViewerViewCache, LayerToggleRendersTheLayer) {
  const fs::path scratch = scratch_dir();
  // The free-space layer switched on between frames (visibility only: no data changes).
  const auto start = render(session_args(scratch) + " --size 1200x800 --step 2 --out " +
                            (scratch / "recipe_source.png").string());
  ASSERT_EQ(start.exit_code, 0) << start.output;
  nlohmann::json recipe = read_json(scratch / "recipe_source.json");
  recipe["panel_settings"]["scene"]["layers"]["free_space"] = true;
  write_json(scratch / "free_space.recipe.json", recipe);
  const auto fig = figure((scratch / "free_space.recipe.json").string() + " --out " +
                          (scratch / "reference_fig.png").string());
  ASSERT_EQ(fig.exit_code, 0) << fig.output;
  Renders r = render_three(
      scratch, 2,
      nlohmann::json{
          {{"frames", 2}}, {{"click", "scene.layer.free_space"}}, {{"move_to", {600, 4}}}, {{"frames", 2}}},
      "--step 2");
  r.reference = scene_view(scratch / "reference_fig.png", scratch / "start.png");
  expect_fresh(r);
}

TEST(ViewerViewCache, CameraButtonRendersTheNewView) {
  const fs::path scratch = scratch_dir();
  // "Z": look along +z (only the camera changes). Reference: the recipe's camera after the click.
  Renders r = render_three(
      scratch, 2,
      nlohmann::json{{{"frames", 2}}, {{"click", "scene.view.z"}}, {{"move_to", {600, 4}}}, {{"frames", 2}}},
      "--step 2");
  nlohmann::json recipe = read_json(scratch / "scripted.json");
  write_json(scratch / "camera.recipe.json", recipe);
  const auto fig = figure((scratch / "camera.recipe.json").string() + " --out " +
                          (scratch / "reference_fig.png").string());
  ASSERT_EQ(fig.exit_code, 0) << fig.output;
  r.reference = scene_view(scratch / "reference_fig.png", scratch / "start.png");
  expect_fresh(r);
}

}  // namespace
}  // namespace haptoscope::viewer_test
