// The Tactile Images heatmap as pixels (widgets/heatmap_raster.hpp) against a brute-force reference:
// every pixel shows the sensel under its centre, or the outline colour on an outlined sensel's inner
// frame; nothing outside the pad.
#include <gtest/gtest.h>

#include <cmath>

#include "widgets/heatmap_raster.hpp"

namespace haptoscope::widgets {
namespace {

HeatmapInput pad(float x, float y, float cell, int rows, int cols) {
  HeatmapInput in;
  in.x = x;
  in.y = y;
  in.cell = cell;
  in.rows = rows;
  in.cols = cols;
  for (int j = 0; j < rows * cols; ++j) {
    in.fill.push_back(IM_COL32(j % 251, j / 251, 7, 255));  // a distinct colour per sensel
    in.outlined.push_back(j % 3 == 0);
  }
  in.outline = IM_COL32(255, 255, 255, 255);
  return in;
}

TEST(HeatmapRaster, EveryPixelShowsTheSenselUnderItsCentreOrItsOutline) {
  for (const HeatmapInput& in :
       {pad(10, 20, 9.0f, 18, 12), pad(3.4f, 7.7f, 6.37f, 5, 4), pad(0, 0, 2.5f, 3, 3)}) {
    const HeatmapRaster r = rasterize_heatmap(in);
    ASSERT_EQ(r.pixels.size(), static_cast<std::size_t>(r.width) * r.height);
    EXPECT_EQ(r.x0, static_cast<int>(std::floor(in.x)));
    EXPECT_EQ(r.width, static_cast<int>(std::ceil(in.x + in.cell * in.cols)) - r.x0);
    int outline_pixels = 0;
    for (int py = 0; py < r.height; ++py)
      for (int px = 0; px < r.width; ++px) {
        const double cx = r.x0 + px + 0.5 - in.x, cy = r.y0 + py + 0.5 - in.y;
        const ImU32 got = r.pixels[static_cast<std::size_t>(py) * r.width + px];
        if (cx < 0 || cy < 0 || cx >= in.cell * in.cols || cy >= in.cell * in.rows) {
          EXPECT_EQ(got, 0u) << "outside the pad at " << px << "," << py;
          continue;
        }
        const int col = static_cast<int>(cx / in.cell), row = static_cast<int>(cy / in.cell);
        const int j = row * in.cols + col;
        // brute force: is the centre on the sensel's inner frame (1 px wide, 1 px inside its border)?
        const double fx = cx - col * in.cell, fy = cy - row * in.cell, lo = 1.0, hi = in.cell - 1.0;
        const auto band = [&](double f) { return (f >= lo && f < lo + 1) || (f > hi - 1 && f <= hi); };
        const auto inside = [&](double f) { return f >= lo && f <= hi; };
        const bool on_frame = (band(fx) && inside(fy)) || (band(fy) && inside(fx));
        const ImU32 want = in.outlined[j] && on_frame ? in.outline : in.fill[j];
        EXPECT_EQ(got, want) << "pixel " << px << "," << py << " sensel " << j;
        outline_pixels += got == in.outline;
      }
    EXPECT_GT(outline_pixels, 0);
  }
}

TEST(HeatmapRaster, OutlinesOnlyTheOutlinedSensels) {
  HeatmapInput in = pad(0, 0, 10.0f, 2, 2);
  in.outlined = {false, true, false, false};
  const HeatmapRaster r = rasterize_heatmap(in);
  ASSERT_EQ(r.width, 20);
  auto at = [&](int x, int y) { return r.pixels[static_cast<std::size_t>(y) * r.width + x]; };
  EXPECT_EQ(at(11, 5), in.outline);  // sensel 1 (x 10..20): its frame is pixels 11 and 18, rows 1 and 8
  EXPECT_EQ(at(18, 5), in.outline);
  EXPECT_EQ(at(15, 1), in.outline);
  EXPECT_EQ(at(10, 5), in.fill[1]);  // its border pixel: not the frame
  EXPECT_EQ(at(15, 5), in.fill[1]);  // its middle
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      if (x < 10 || y >= 10) {
        EXPECT_NE(at(x, y), in.outline) << x << "," << y;
      }
}

TEST(HeatmapRaster, EmptyOrDegenerateInputGivesNoPixels) {
  EXPECT_TRUE(rasterize_heatmap(HeatmapInput{}).pixels.empty());
  HeatmapInput in = pad(0, 0, 0.0f, 2, 2);
  EXPECT_TRUE(rasterize_heatmap(in).pixels.empty());
  in = pad(0, 0, 4.0f, 2, 2);
  in.fill.resize(1);  // fewer readings than sensels: the missing ones stay transparent
  const HeatmapRaster r = rasterize_heatmap(in);
  EXPECT_EQ(r.pixels[static_cast<std::size_t>(2) * r.width + 6], 0u);
  EXPECT_NE(r.pixels[static_cast<std::size_t>(2) * r.width + 2], 0u);
}

}  // namespace
}  // namespace haptoscope::widgets
