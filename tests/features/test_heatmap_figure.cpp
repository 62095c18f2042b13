// Heat-map figures: size, cell colours read back from the PNG, the colour scale, input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/features/heatmap_figure.hpp"

namespace haptoscope::features {
namespace {

std::string temp_png(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("haptoscope_" + name + ".png")).string();
}

HeatmapFigure example() {
  HeatmapFigure f;
  f.title = {"Test figure (3 dimensions)", "normalised to max"};
  f.colorbar_label = "distance / max";
  f.labels = {"cube 5cm face", "sphere r3cm", "cyl r10cm curved"};
  f.groups = {0, 1, 2};
  f.values = Eigen::MatrixXd::Zero(3, 3);
  f.values(0, 1) = f.values(1, 0) = 8.0;
  f.values(0, 2) = f.values(2, 0) = 2.0;
  f.values(1, 2) = f.values(2, 1) = 5.0;
  return f;
}

cv::Vec3b expected_bgr(double t) {
  const auto rgb = heatmap_rgb(t);
  return {rgb[2], rgb[1], rgb[0]};
}

TEST(HeatmapFigure, ColourScaleRunsFromBrightYellowToDullRed) {
  const auto low = heatmap_rgb(0.0), high = heatmap_rgb(1.0), mid = heatmap_rgb(0.5);
  EXPECT_GE(low[0], 240);  // bright yellow: red and green high, blue low
  EXPECT_GE(low[1], 240);
  EXPECT_LE(low[2], 120);
  EXPECT_LE(high[0], 170);  // dull red: red moderate, green and blue low
  EXPECT_GE(high[0], 110);
  EXPECT_LE(high[1], 40);
  EXPECT_LE(high[2], 40);
  EXPECT_GT(low[1], mid[1]);  // green falls monotonically
  EXPECT_GT(mid[1], high[1]);
  EXPECT_EQ(heatmap_rgb(-1.0), low);  // clamped
  EXPECT_EQ(heatmap_rgb(2.0), high);
}

TEST(HeatmapFigure, PngHasTheLayoutSizeAndEachCellTheColourOfItsNormalisedValue) {
  const HeatmapFigure f = example();
  const std::string path = temp_png("heatmap_cells");
  const Status st = write_heatmap_png(f, path);
  ASSERT_TRUE(st.ok()) << st.error().message;
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const HeatmapLayout l = heatmap_layout(f);
  EXPECT_EQ(image.cols, l.width);
  EXPECT_EQ(image.rows, l.height);
  EXPECT_EQ(l.cell, 30);
  // Room for the labels: the grid starts right of the row labels and below the title.
  EXPECT_GT(l.grid_x, 80);
  EXPECT_GT(l.grid_y, 30);
  EXPECT_GT(l.height, l.grid_y + 3 * l.cell + 80);  // rotated column labels below the grid
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const cv::Point centre(l.grid_x + j * l.cell + l.cell / 2, l.grid_y + i * l.cell + l.cell / 2);
      EXPECT_EQ(image.at<cv::Vec3b>(centre), expected_bgr(f.values(i, j) / 8.0)) << i << "," << j;
    }
  }
  // The largest value is dull red, the diagonal bright yellow, 2/8 in between.
  const cv::Point max_cell(l.grid_x + 1 * l.cell + 5, l.grid_y + 0 * l.cell + 5);
  EXPECT_EQ(image.at<cv::Vec3b>(max_cell), expected_bgr(1.0));
  EXPECT_NE(expected_bgr(0.25), expected_bgr(0.0));
  // Row labels are drawn (dark pixels left of the grid, in row 0).
  int dark = 0;
  for (int x = 0; x < l.grid_x; ++x)
    for (int y = l.grid_y; y < l.grid_y + l.cell; ++y) dark += image.at<cv::Vec3b>(y, x)[0] < 100 ? 1 : 0;
  EXPECT_GT(dark, 20);
  std::filesystem::remove(path);
}

TEST(HeatmapFigure, RejectsMismatchedOrNegativeValues) {
  HeatmapFigure f = example();
  f.values = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_FALSE(write_heatmap_png(f, temp_png("bad")).ok());
  f = example();
  f.values(0, 1) = -1.0;
  EXPECT_FALSE(write_heatmap_png(f, temp_png("bad")).ok());
  f = example();
  f.groups = {0};
  EXPECT_FALSE(write_heatmap_png(f, temp_png("bad")).ok());
  EXPECT_FALSE(write_heatmap_png(example(), "/nonexistent-dir/x.png").ok());
}

}  // namespace
}  // namespace haptoscope::features
