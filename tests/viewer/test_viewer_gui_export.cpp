// The viewer's own export (File > Export figure, Ctrl+E) through the real OSMesa path, driven by
// scripted ImGui input as a user would: the recipe it writes carries every display option that changes
// the picture (here the Tactile Images and 3-D Scene edge toggles, k, the windows), so `haptoscope
// figure RECIPE.json` gives the pixels the viewer showed; a panel's export has the panel's on-screen
// content size times the scale. And the 3-D Scene's colour-by-height mode.

#include <Eigen/Geometry>
#include <algorithm>
#include <regex>

#include "core/engine/engine.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/golden_compare.hpp"
#include "tests/viewer/scene_projection.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

// The recipes an input script's exports wrote ("export: wrote the recipe PATH" lines), in order.
std::vector<std::string> export_recipes(const std::string& output) {
  std::vector<std::string> paths;
  const std::regex wrote(R"(export: wrote the recipe (\S+\.json))");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), wrote); it != std::sregex_iterator();
       ++it)
    paths.push_back((*it)[1].str());
  return paths;
}

int differing_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || a.size() != b.size()) return -1;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(grey);
}

// Ctrl+E, the choices clicked in the dialog, Export; then the pointer leaves every item (no hover).
nlohmann::json export_actions(const std::string& panel, int scale) {
  return nlohmann::json::array({{{"key", "E"}, {"ctrl", true}},
                                {{"frames", 2}},
                                {{"click", "export.panel." + panel}},
                                {{"click", "export.scale." + std::to_string(scale)}},
                                {{"click", "export.go"}},
                                {{"move_to", {-50, -50}}},
                                {{"frames", 2}}});
}

TEST(ViewerGuiExport, TheWindowsExportReproducesWhatTheViewerShowsWithItsToggles) {
  const fs::path scratch = scratch_dir();
  // The user turns on the edges in Tactile Images and the 3-D Scene, then exports the whole window.
  nlohmann::json script = {{{"frames", 2}}, {{"click", "tactile.edges"}}, {{"click", "scene.edges"}}};
  for (const auto& a : export_actions("window", 1)) script.push_back(a);
  write_json(scratch / "script.json", script);
  auto shown = render(session_args(scratch) + " --step 3 --size 1280x800 --input " +
                      (scratch / "script.json").string() + " --out " + (scratch / "shown.png").string());
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  const auto recipes = export_recipes(shown.output);
  ASSERT_EQ(recipes.size(), 1u) << shown.output;
  const nlohmann::json recipe = read_json(recipes[0]);
  EXPECT_EQ(recipe["size"], nlohmann::json({1280, 800}));
  EXPECT_EQ(recipe["panel_settings"]["tactile"]["edges"], true) << recipe.dump(2);
  EXPECT_EQ(recipe["panel_settings"]["scene"]["layers"]["edges"], true) << recipe.dump(2);
  EXPECT_EQ(recipe["panel_settings"]["hypotheses"]["k"], 10);
  ASSERT_TRUE(recipe["panel_settings"]["window"]["windows"].contains("scene")) << recipe.dump(2);

  // figure RECIPE.json gives the pixels the viewer showed after the export.
  auto again = figure(recipes[0] + " --out " + (scratch / "again.png").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const cv::Mat viewer = read_png(scratch / "shown.png"), figure_image = read_png(scratch / "again.png");
  ASSERT_FALSE(viewer.empty());
  EXPECT_EQ(differing_pixels(viewer, figure_image), 0) << "figure must give the viewer's pixels";

  // Each toggle changes the picture: the recipe without them (as before recipes carried them) does not.
  nlohmann::json without = recipe;
  without["panel_settings"]["tactile"]["edges"] = false;
  without["panel_settings"]["scene"]["layers"]["edges"] = false;
  write_json(scratch / "without.json", without);
  auto plain = figure((scratch / "without.json").string() + " --out " + (scratch / "plain.png").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_GT(differing_pixels(viewer, read_png(scratch / "plain.png")), 0);
  // k too: one row instead of the top 10.
  nlohmann::json top1 = recipe;
  top1["panel_settings"]["hypotheses"]["k"] = 1;
  write_json(scratch / "top1.json", top1);
  auto one = figure((scratch / "top1.json").string() + " --out " + (scratch / "top1.png").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_GT(differing_pixels(viewer, read_png(scratch / "top1.png")), 500) << "rows 2..10 are gone";
  EXPECT_EQ(read_json(scratch / "top1.json")["panel_settings"]["hypotheses"]["k"], 1);
  fs::remove_all(scratch);
}

TEST(ViewerGuiExport, APanelsExportHasItsOnScreenContentSizeTimesTheScale) {
  const fs::path scratch = scratch_dir();
  nlohmann::json script = {{{"frames", 2}}};
  for (const auto& a : export_actions("scene", 1)) script.push_back(a);
  for (const auto& a : export_actions("scene", 2)) script.push_back(a);
  write_json(scratch / "script.json", script);
  auto shown = render(session_args(scratch) + " --step 2 --size 1400x900 --input " +
                      (scratch / "script.json").string() + " --out " + (scratch / "window.png").string());
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  const auto recipes = export_recipes(shown.output);
  ASSERT_EQ(recipes.size(), 2u) << shown.output;
  const nlohmann::json window = read_json(scratch / "window.json");
  const auto& on_screen = window["panel_settings"]["window"]["content"]["scene"];
  ASSERT_TRUE(on_screen.is_array()) << window.dump(2);
  // The left slot of a 1400x900 window: 42 % of the width, not the old fixed 900x700.
  EXPECT_NEAR(on_screen[0].get<double>(), 0.42 * 1400 - 16, 2.0);

  for (int i = 0; i < 2; ++i) {
    const int scale = i + 1;
    const nlohmann::json recipe = read_json(recipes[static_cast<std::size_t>(i)]);
    EXPECT_EQ(recipe["scale"], scale);
    const fs::path out = scratch / ("scene" + std::to_string(scale) + ".png");
    auto f = figure(recipes[static_cast<std::size_t>(i)] + " --out " + out.string());
    ASSERT_EQ(f.exit_code, 0) << f.output;
    const cv::Mat image = read_png(out);
    EXPECT_EQ(image.cols, recipe["size"][0].get<int>() * scale);
    EXPECT_EQ(image.rows, recipe["size"][1].get<int>() * scale);
    // The panel's content area in the figure is the one it had on screen (times the scale).
    const nlohmann::json drawn = read_json(fs::path(out).replace_extension(".json"));
    const auto& content = drawn["panel_settings"]["window"]["content"]["scene"];
    ASSERT_TRUE(content.is_array()) << drawn.dump(2);
    EXPECT_NEAR(content[0].get<double>(), on_screen[0].get<double>(), 1.0);
    EXPECT_NEAR(content[1].get<double>(), on_screen[1].get<double>(), 1.0);
    if (scale != 1) continue;
    // At 1x the 3-D view is the viewer's, pixel for pixel: same size, same camera, same picture.
    const View in_window = view_from_recipe(window), in_figure = view_from_recipe(drawn);
    ASSERT_NEAR(in_figure.w, in_window.w, 0.5);
    ASSERT_NEAR(in_figure.h, in_window.h, 0.5);
    const int w = static_cast<int>(in_window.w) - 2, h = static_cast<int>(in_window.h) - 2;
    const cv::Mat a = read_png(scratch / "window.png")(
        cv::Rect(static_cast<int>(in_window.x) + 1, static_cast<int>(in_window.y) + 1, w, h));
    const cv::Mat b =
        image(cv::Rect(static_cast<int>(in_figure.x) + 1, static_cast<int>(in_figure.y) + 1, w, h));
    const GoldenComparison c = compare_to_golden(b, a, GoldenBudget{});
    EXPECT_TRUE(c.within(GoldenBudget{})) << c.differing << " of " << c.total << " pixels differ";
  }
  fs::remove_all(scratch);
}

geometry::Cloud cloud_before(const fs::path& session_path, int step) {
  auto session = session::read_session(session_path.string());
  EXPECT_TRUE(session.ok()) << session.error().message;
  const auto maps = mapping::map_session(*session, engine::mapping_params_for({}), step);
  return maps.back().cumulative_cloud;
}

TEST(ViewerGuiExport, TheSceneColoursContactsByHeightWhenAsked) {
  const fs::path scratch = scratch_dir();
  auto r = render(session_args(scratch) + " --step 3 --panel scene --size 480x400 --out " +
                  (scratch / "first.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json recipe = read_json(scratch / "first.json");
  auto& layers = recipe["panel_settings"]["scene"]["layers"];
  EXPECT_EQ(layers["colour_by"], "step");
  for (const char* off : {"current_step", "hypothesis", "ground_truth", "free_space", "pads"})
    layers[off] = false;
  cv::Mat images[2];
  const char* modes[2] = {"step", "height"};
  for (int i = 0; i < 2; ++i) {
    layers["colour_by"] = modes[i];
    write_json(scratch / "mode.json", recipe);
    const fs::path out = scratch / (std::string(modes[i]) + ".png");
    auto f = figure((scratch / "mode.json").string() + " --out " + out.string());
    ASSERT_EQ(f.exit_code, 0) << f.output;
    images[i] = read_png(out);
  }
  EXPECT_EQ(read_json(scratch / "height.json")["panel_settings"]["scene"]["layers"]["colour_by"], "height");
  const View view = view_from_recipe(read_json(scratch / "height.json"));
  // The points of steps 0..2 (step 3's are hidden with "this step" off), lowest and highest tenth by z:
  // by height the high ones are brighter (viridis rises in luminance), by step not necessarily.
  geometry::Cloud cloud = cloud_before(scratch / "box.hsession", 2);
  ASSERT_GT(cloud.size(), 30u);
  std::sort(cloud.begin(), cloud.end(), [](const auto& a, const auto& b) { return a.z() < b.z(); });
  auto mean_luminance = [&](const cv::Mat& image, std::size_t from, std::size_t to) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = from; i < to; ++i) {
      double px = 0, py = 0;
      if (!project(view, cloud[i], px, py) || px < view.x + 2 || py < view.y + 2 ||
          px > view.x + view.w - 2 || py > view.y + view.h - 2)
        continue;
      const cv::Vec3b c = image.at<cv::Vec3b>(static_cast<int>(py), static_cast<int>(px));
      if (is_background(c)) continue;
      sum += 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
      ++n;
    }
    return n > 0 ? sum / n : -1.0;
  };
  const std::size_t tenth = cloud.size() / 10;
  const double low = mean_luminance(images[1], 0, tenth),
               high = mean_luminance(images[1], cloud.size() - tenth, cloud.size());
  ASSERT_GE(low, 0);
  ASSERT_GE(high, 0);
  EXPECT_GT(high, low + 40) << "by height: the highest points bright, the lowest dark";
  EXPECT_GT(differing_pixels(images[0], images[1]), 100) << "the two modes colour the points differently";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
