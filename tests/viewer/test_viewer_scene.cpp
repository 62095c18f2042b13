// The 3-D Scene panel through the real OSMesa path: the contact cloud's pixels appear where the
// points project with the camera the recipe records (a pinhole projection computed here, independent
// of VTK), nowhere else, and hidden layers leave no pixels.

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/engine/engine.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/scene_projection.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

geometry::Cloud reference_cloud(const fs::path& session_path, int step) {
  auto session = session::read_session(session_path.string());
  EXPECT_TRUE(session.ok()) << session.error().message;
  const auto maps = mapping::map_session(*session, engine::mapping_params_for({}), step);
  return maps.back().cumulative_cloud;
}

// Renders the scene at `step` with the layers given, via a recipe (render once, edit, figure).
cv::Mat render_scene(const fs::path& scratch, int step, const nlohmann::json& layers,
                     nlohmann::json& recipe) {
  auto r = render(session_args(scratch) + " --step " + std::to_string(step) +
                  " --panel scene --size 480x400 --out " + (scratch / "first.png").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  recipe = read_json(scratch / "first.json");
  for (const auto& [key, value] : layers.items()) recipe["panel_settings"]["scene"]["layers"][key] = value;
  write_json(scratch / "edited.json", recipe);
  auto f = figure((scratch / "edited.json").string() + " --out " + (scratch / "scene.png").string());
  EXPECT_EQ(f.exit_code, 0) << f.output;
  recipe = read_json(scratch / "scene.json");
  return read_png(scratch / "scene.png");
}

TEST(ViewerScene, ContactPixelsAppearWhereThePointsProjectAndNowhereElse) {
  const fs::path scratch = scratch_dir();
  nlohmann::json recipe;
  const nlohmann::json only_contacts = {{"contacts", true},
                                        {"current_step", true},
                                        {"hypothesis", false},
                                        {"ground_truth", false},
                                        {"free_space", false},
                                        {"pads", false}};
  const cv::Mat image = render_scene(scratch, 3, only_contacts, recipe);
  ASSERT_FALSE(image.empty());
  const View view = view_from_recipe(recipe);
  ASSERT_GT(view.w, 100);
  ASSERT_GT(view.h, 100);
  const geometry::Cloud cloud = reference_cloud(scratch / "box.hsession", 3);
  ASSERT_GT(cloud.size(), 20u);

  // Every visible point: a non-background pixel within 2 px of its projection.
  cv::Mat near(image.rows, image.cols, CV_8U, cv::Scalar(0));  // within 7 px of some projection
  int inside = 0, hit = 0;
  for (const auto& p : cloud) {
    double px = 0, py = 0;
    if (!project(view, p, px, py)) continue;
    if (px < view.x + 3 || py < view.y + 3 || px > view.x + view.w - 3 || py > view.y + view.h - 3) continue;
    ++inside;
    bool found = false;
    for (int dy = -2; dy <= 2 && !found; ++dy)
      for (int dx = -2; dx <= 2 && !found; ++dx)
        found = !is_background(image.at<cv::Vec3b>(static_cast<int>(py) + dy, static_cast<int>(px) + dx));
    hit += found;
    cv::circle(near, cv::Point(static_cast<int>(px), static_cast<int>(py)), 7, cv::Scalar(255), -1);
  }
  ASSERT_GT(inside, 20) << "the recorded camera should frame the cloud";
  EXPECT_GE(hit, inside * 95 / 100) << hit << " of " << inside << " projected points have pixels";

  // Away from every projection the view is background.
  int far = 0, stray = 0;
  for (int y = static_cast<int>(view.y) + 1; y < static_cast<int>(view.y + view.h) - 1; ++y)
    for (int x = static_cast<int>(view.x) + 1; x < static_cast<int>(view.x + view.w) - 1; ++x) {
      if (near.at<std::uint8_t>(y, x)) continue;
      ++far;
      stray += !is_background(image.at<cv::Vec3b>(y, x));
    }
  EXPECT_LT(stray, far / 1000 + 1) << stray << " stray pixels of " << far;
  fs::remove_all(scratch);
}

TEST(ViewerScene, HiddenLayersLeaveNoPixelsAndTheHypothesisLayerDraws) {
  const fs::path scratch = scratch_dir();
  nlohmann::json recipe;
  const nlohmann::json none = {{"contacts", false},
                               {"current_step", false},
                               {"hypothesis", false},
                               {"ground_truth", false},
                               {"free_space", false},
                               {"pads", false}};
  const cv::Mat empty = render_scene(scratch, 2, none, recipe);
  ASSERT_FALSE(empty.empty());
  const View view = view_from_recipe(recipe);
  const cv::Rect rect(static_cast<int>(view.x) + 1, static_cast<int>(view.y) + 1,
                      static_cast<int>(view.w) - 2, static_cast<int>(view.h) - 2);
  auto count_drawn = [&](const cv::Mat& img) {
    int drawn = 0;
    for (int y = rect.y; y < rect.y + rect.height; ++y)
      for (int x = rect.x; x < rect.x + rect.width; ++x) drawn += !is_background(img.at<cv::Vec3b>(y, x));
    return drawn;
  };
  // The status text of an empty view is not drawn: the step has results.
  EXPECT_EQ(count_drawn(empty), 0);

  const nlohmann::json hypothesis_only = {{"contacts", false},
                                          {"current_step", false},
                                          {"hypothesis", true},
                                          {"ground_truth", false},
                                          {"free_space", false},
                                        {"pads", false}};
  const cv::Mat object = render_scene(scratch, 2, hypothesis_only, recipe);
  EXPECT_GT(count_drawn(object), 500) << "the top-1 hypothesis's object points should cover part of the view";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
