// Export through the real OSMesa path: --scale 2 re-renders with twice the pixels per side and the
// same content; `figure RECIPE.json` reproduces a render exactly; bad input is a clear error.

#include <opencv2/imgproc.hpp>

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

TEST(ViewerExport, ScaleTwoHasTwicePixelsPerSideAndTheSameContent) {
  const fs::path scratch = scratch_dir();
  auto one = render(session_args(scratch) + " --step 3 --panel scene --size 400x320 --out " +
                    (scratch / "x1.png").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  auto two = render(session_args(scratch) + " --step 3 --panel scene --size 400x320 --scale 2 --out " +
                    (scratch / "x2.png").string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const cv::Mat a = read_png(scratch / "x1.png"), b = read_png(scratch / "x2.png");
  ASSERT_EQ(a.cols, 400);
  ASSERT_EQ(a.rows, 320);
  ASSERT_EQ(b.cols, 800);
  ASSERT_EQ(b.rows, 640);
  // Same content: the 2x image box-filtered down to 1x is close to the 1x image (text and points are
  // re-rendered, not scaled, so only a tolerance applies), while a shifted copy is not.
  cv::Mat down;
  cv::resize(b, down, a.size(), 0, 0, cv::INTER_AREA);
  cv::Mat diff;
  cv::absdiff(a, down, diff);
  const double mean_diff = cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2];
  cv::Mat shifted = cv::Mat::zeros(a.size(), a.type());
  a(cv::Rect(0, 0, a.cols - 40, a.rows)).copyTo(shifted(cv::Rect(40, 0, a.cols - 40, a.rows)));
  cv::absdiff(a, shifted, diff);
  const double shifted_diff = cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2];
  EXPECT_LT(mean_diff, 12.0);
  EXPECT_LT(mean_diff, shifted_diff / 2) << "1x vs 2x " << mean_diff << ", 1x vs shifted " << shifted_diff;
  const auto recipe = read_json(scratch / "x2.json");
  EXPECT_EQ(recipe["scale"], 2);
  EXPECT_EQ(recipe["size"][0], 400);
  fs::remove_all(scratch);
}

TEST(ViewerExport, FigureRecipeReproducesTheRenderExactly) {
  const fs::path scratch = scratch_dir();
  auto r =
      render(session_args(scratch) + " --step 1 --size 1000x640 --out " + (scratch / "window.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto recipe = read_json(scratch / "window.json");
  EXPECT_EQ(recipe["format"], "haptoscope.figure.v1");
  EXPECT_EQ(recipe["step"], 1);
  EXPECT_EQ(recipe["panel"], "window");
  EXPECT_EQ(recipe["method"], "bricpsf");
  EXPECT_EQ(recipe["params"]["num_hypotheses"], 20);
  EXPECT_EQ(recipe["session_hash"].get<std::string>().size(), 64u);
  ASSERT_TRUE(recipe["panel_settings"].contains("scene"));

  auto f = figure((scratch / "window.json").string() + " --out " + (scratch / "again.png").string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const cv::Mat a = read_png(scratch / "window.png"), b = read_png(scratch / "again.png");
  ASSERT_EQ(a.size(), b.size());
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "figure must give the same pixels";
  fs::remove_all(scratch);
}

TEST(ViewerExport, FigureRefusesAChangedSessionAndBadRecipes) {
  const fs::path scratch = scratch_dir();
  auto r = render(session_args(scratch) + " --step 0 --panel scene --size 200x160 --out " +
                  (scratch / "a.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto recipe = read_json(scratch / "a.json");
  recipe["session_hash"] = std::string(64, '0');
  write_json(scratch / "changed.json", recipe);
  auto changed = figure((scratch / "changed.json").string());
  EXPECT_NE(changed.exit_code, 0);
  EXPECT_NE(changed.output.find("measurements changed"), std::string::npos) << changed.output;

  recipe = read_json(scratch / "a.json");
  recipe["step"] = "three";
  write_json(scratch / "bad.json", recipe);
  auto bad = figure((scratch / "bad.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("bad.json: step: expected a step number"), std::string::npos) << bad.output;
  fs::remove_all(scratch);
}

TEST(ViewerExport, RenderErrorsNameTheInput) {
  const fs::path scratch = scratch_dir();
  std::ofstream(scratch / "corrupt.hsession") << "this is not a session";
  auto corrupt =
      render((scratch / "corrupt.hsession").string() + " --db " + (data_dir() / "objects.hdb").string() +
             " --step 0 --out " + (scratch / "c.png").string());
  EXPECT_NE(corrupt.exit_code, 0);
  EXPECT_NE(corrupt.output.find("corrupt.hsession"), std::string::npos) << corrupt.output;
  EXPECT_FALSE(fs::exists(scratch / "c.png"));

  auto past = render(session_args(scratch) + " --step 99 --out " + (scratch / "p.png").string());
  EXPECT_NE(past.exit_code, 0);
  EXPECT_NE(past.output.find("past the session's last step 3"), std::string::npos) << past.output;

  auto panel =
      render(session_args(scratch) + " --step 0 --panel nonsense --out " + (scratch / "n.png").string());
  EXPECT_NE(panel.exit_code, 0);
  EXPECT_NE(panel.output.find("unknown panel \"nonsense\""), std::string::npos) << panel.output;
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
