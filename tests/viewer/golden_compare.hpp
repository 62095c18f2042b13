#pragma once
// Golden-image comparison with a per-pixel tolerance budget (tests/data/golden/README.md):
// a pixel differs when one of its channels differs by more than `channel_tolerance` (of 255); an image
// passes when at most `max_differing_fraction` of its pixels differ and the sizes agree. The budget
// absorbs rasterisation noise (llvmpipe on another CPU: rounding in an antialiased edge); a changed
// number, label, point or colour in a panel changes far more pixels than it allows.

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace haptoscope::viewer_test {

struct GoldenBudget {
  int channel_tolerance = 8;              // of 255, per channel
  double max_differing_fraction = 0.001;  // 0.1 % of the pixels
};

struct GoldenComparison {
  bool same_size = false;
  int differing = 0;         // pixels with a channel difference > channel_tolerance
  int total = 0;             // pixels compared
  int max_channel_diff = 0;  // largest channel difference anywhere
  cv::Mat diff_image;        // BGR: the golden dimmed, differing pixels red, smaller differences blue
  [[nodiscard]] double fraction() const { return total > 0 ? static_cast<double>(differing) / total : 1.0; }
  [[nodiscard]] bool within(const GoldenBudget& b) const {
    return same_size && fraction() <= b.max_differing_fraction;
  }
};

// actual, golden: 8-bit BGR images (cv::imread colour).
inline GoldenComparison compare_to_golden(const cv::Mat& actual, const cv::Mat& golden,
                                          const GoldenBudget& budget) {
  GoldenComparison c;
  c.same_size = !actual.empty() && actual.size() == golden.size() && actual.type() == golden.type() &&
                actual.type() == CV_8UC3;
  if (!c.same_size) return c;
  c.total = actual.rows * actual.cols;
  cv::Mat grey;
  cv::cvtColor(golden, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey * 0.3, c.diff_image, cv::COLOR_GRAY2BGR);
  for (int y = 0; y < actual.rows; ++y)
    for (int x = 0; x < actual.cols; ++x) {
      const cv::Vec3b a = actual.at<cv::Vec3b>(y, x), g = golden.at<cv::Vec3b>(y, x);
      int d = 0;
      for (int ch = 0; ch < 3; ++ch)
        d = std::max(d, std::abs(static_cast<int>(a[ch]) - static_cast<int>(g[ch])));
      c.max_channel_diff = std::max(c.max_channel_diff, d);
      if (d > budget.channel_tolerance) {
        ++c.differing;
        c.diff_image.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 255);
      } else if (d > 0) {
        c.diff_image.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 120, 0);
      }
    }
  return c;
}

}  // namespace haptoscope::viewer_test
