// Heat-map figures with OpenCV (the only OpenCV translation unit of core/features). Text in Hershey
// fonts; column labels are drawn into their own image and rotated by 90 degrees.
#include "core/features/heatmap_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace haptoscope::features {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTitleFont = cv::FONT_HERSHEY_DUPLEX;
constexpr double kLabelScale = 0.45;
constexpr double kTitleScale = 0.65;
constexpr double kSubtitleScale = 0.48;
constexpr int kCell = 30;
constexpr int kPad = 14;
constexpr int kLabelGap = 7;
constexpr int kBarGap = 22;
constexpr int kBarWidth = 22;
constexpr int kTickLength = 5;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGroupLine(60, 60, 60);

struct Text {
  int width = 0;
  int height = 0;  // above the baseline
  int baseline = 0;
};

Text measure(const std::string& s, int font, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, font, scale, 1, &baseline);
  return {size.width, size.height, baseline};
}

int max_label_width(const HeatmapFigure& f) {
  int w = 0;
  for (const std::string& l : f.labels) w = std::max(w, measure(l, kFont, kLabelScale).width);
  return w;
}

int title_line_height(std::size_t line) {
  const Text t = measure("Ag", line == 0 ? kTitleFont : kFont, line == 0 ? kTitleScale : kSubtitleScale);
  return t.height + t.baseline + 8;
}

// Text drawn horizontally into its own white image, rotated to read bottom to top.
cv::Mat rotated_text(const std::string& s, double scale) {
  const Text t = measure(s, kFont, scale);
  cv::Mat tile(t.height + t.baseline + 4, t.width + 4, CV_8UC3, kWhite);
  cv::putText(tile, s, cv::Point(2, t.height + 2), kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::Mat out;
  cv::rotate(tile, out, cv::ROTATE_90_COUNTERCLOCKWISE);
  return out;
}

void paste(cv::Mat& canvas, const cv::Mat& tile, int x, int y) {
  const cv::Rect target = cv::Rect(x, y, tile.cols, tile.rows) & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (target.area() == 0) return;
  tile(cv::Rect(target.x - x, target.y - y, target.width, target.height)).copyTo(canvas(target));
}

cv::Scalar bgr(double t) {
  const auto c = heatmap_rgb(t);
  return {static_cast<double>(c[2]), static_cast<double>(c[1]), static_cast<double>(c[0])};
}

}  // namespace

std::array<std::uint8_t, 3> heatmap_rgb(double t) {
  // Bright yellow -> orange -> dull red (thesis Figures 4.1-4.4).
  constexpr double kStops[][4] = {
      {0.00, 255, 255, 90}, {0.35, 250, 190, 40}, {0.70, 215, 100, 30}, {1.00, 140, 25, 20}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  std::size_t k = 1;
  while (k + 1 < std::size(kStops) && t > kStops[k][0]) ++k;
  const double* a = kStops[k - 1];
  const double* b = kStops[k];
  const double u = (t - a[0]) / (b[0] - a[0]);
  std::array<std::uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c)
    rgb[static_cast<std::size_t>(c)] =
        static_cast<std::uint8_t>(std::lround(a[c + 1] + u * (b[c + 1] - a[c + 1])));
  return rgb;
}

HeatmapLayout heatmap_layout(const HeatmapFigure& f) {
  const int n = static_cast<int>(f.labels.size());
  const int label_w = max_label_width(f);
  int title_h = 0, title_w = 0;
  for (std::size_t i = 0; i < f.title.size(); ++i) {
    title_h += title_line_height(i);
    title_w = std::max(
        title_w,
        measure(f.title[i], i == 0 ? kTitleFont : kFont, i == 0 ? kTitleScale : kSubtitleScale).width);
  }
  HeatmapLayout l;
  l.cell = kCell;
  l.grid_x = kPad + label_w + kLabelGap;
  l.grid_y = kPad + title_h + kPad / 2;
  const int grid = n * kCell;
  const Text tick = measure("0.00", kFont, kLabelScale);
  const Text bar_label = measure(f.colorbar_label, kFont, kLabelScale);
  const int right = l.grid_x + grid + kBarGap + kBarWidth + kTickLength + 4 + tick.width + 10 +
                    bar_label.height + bar_label.baseline + 4 + kPad;
  l.width = std::max(right, title_w + 2 * kPad);
  l.height = l.grid_y + grid + kLabelGap + label_w + 4 + kPad;
  return l;
}

Status write_heatmap_png(const HeatmapFigure& f, const std::string& path) {
  const auto n = static_cast<Eigen::Index>(f.labels.size());
  if (f.values.rows() != n || f.values.cols() != n)
    return make_error(path, "heat map",
                      "values are " + std::to_string(f.values.rows()) + " x " +
                          std::to_string(f.values.cols()) + " for " + std::to_string(n) + " labels");
  if (!f.groups.empty() && f.groups.size() != f.labels.size())
    return make_error(path, "heat map", "groups must be empty or one per label");
  if (n > 0 && (!f.values.allFinite() || f.values.minCoeff() < 0.0))
    return make_error(path, "heat map", "values must be finite and >= 0");
  const double max = n > 0 ? f.values.maxCoeff() : 0.0;

  const HeatmapLayout l = heatmap_layout(f);
  cv::Mat canvas(l.height, l.width, CV_8UC3, kWhite);
  const int grid = static_cast<int>(n) * l.cell;

  // Title lines.
  int y = kPad;
  for (std::size_t i = 0; i < f.title.size(); ++i) {
    const int font = i == 0 ? kTitleFont : kFont;
    const double scale = i == 0 ? kTitleScale : kSubtitleScale;
    const Text t = measure(f.title[i], font, scale);
    const int x = std::max(kPad, (l.width - t.width) / 2);
    cv::putText(canvas, f.title[i], cv::Point(x, y + t.height), font, scale, kBlack, 1, cv::LINE_AA);
    y += title_line_height(i);
  }

  // Cells (no anti-aliasing: every pixel of a cell has its value's colour).
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double t = max > 0.0 ? f.values(i, j) / max : 0.0;
      const cv::Rect cell(l.grid_x + static_cast<int>(j) * l.cell, l.grid_y + static_cast<int>(i) * l.cell,
                          l.cell, l.cell);
      cv::rectangle(canvas, cell, bgr(t), cv::FILLED);
    }
  }
  // Group separators and the frame.
  for (std::size_t k = 1; k < f.groups.size(); ++k) {
    if (f.groups[k] == f.groups[k - 1]) continue;
    const int p = static_cast<int>(k) * l.cell;
    cv::line(canvas, {l.grid_x + p, l.grid_y}, {l.grid_x + p, l.grid_y + grid - 1}, kGroupLine, 1);
    cv::line(canvas, {l.grid_x, l.grid_y + p}, {l.grid_x + grid - 1, l.grid_y + p}, kGroupLine, 1);
  }
  if (n > 0) cv::rectangle(canvas, cv::Rect(l.grid_x - 1, l.grid_y - 1, grid + 2, grid + 2), kBlack, 1);

  // Row labels, right-aligned to the grid; column labels rotated, ending at the grid.
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string& s = f.labels[static_cast<std::size_t>(i)];
    const Text t = measure(s, kFont, kLabelScale);
    const int centre = l.grid_y + static_cast<int>(i) * l.cell + l.cell / 2;
    cv::putText(canvas, s, cv::Point(l.grid_x - kLabelGap - t.width, centre + t.height / 2), kFont,
                kLabelScale, kBlack, 1, cv::LINE_AA);
    const cv::Mat tile = rotated_text(s, kLabelScale);
    paste(canvas, tile, l.grid_x + static_cast<int>(i) * l.cell + (l.cell - tile.cols) / 2,
          l.grid_y + grid + kLabelGap - 2);
  }

  // Colour bar: 1 (dull red) at the top, 0 (bright yellow) at the bottom, ticks every 0.25.
  if (grid > 1) {
    const int bx = l.grid_x + grid + kBarGap;
    for (int r = 0; r < grid; ++r) {
      const double t = 1.0 - static_cast<double>(r) / (grid - 1);
      cv::line(canvas, {bx, l.grid_y + r}, {bx + kBarWidth - 1, l.grid_y + r}, bgr(t), 1);
    }
    cv::rectangle(canvas, cv::Rect(bx - 1, l.grid_y - 1, kBarWidth + 2, grid + 2), kBlack, 1);
    int tick_w = 0;
    for (int k = 0; k <= 4; ++k) {
      const double t = k / 4.0;
      const int ty = l.grid_y + static_cast<int>(std::lround((1.0 - t) * (grid - 1)));
      cv::line(canvas, {bx + kBarWidth, ty}, {bx + kBarWidth + kTickLength, ty}, kBlack, 1);
      char text[16];
      std::snprintf(text, sizeof text, "%.2f", t);
      const Text m = measure(text, kFont, kLabelScale);
      tick_w = std::max(tick_w, m.width);
      cv::putText(canvas, text, cv::Point(bx + kBarWidth + kTickLength + 4, ty + m.height / 2), kFont,
                  kLabelScale, kBlack, 1, cv::LINE_AA);
    }
    if (!f.colorbar_label.empty()) {
      const cv::Mat tile = rotated_text(f.colorbar_label, kLabelScale);
      paste(canvas, tile, bx + kBarWidth + kTickLength + 4 + tick_w + 10, l.grid_y + (grid - tile.rows) / 2);
    }
  }

  try {
    if (!cv::imwrite(path, canvas, {cv::IMWRITE_PNG_COMPRESSION, 9}))
      return make_error(path, "", "cannot write the PNG");
  } catch (const cv::Exception& e) {
    return make_error(path, "", std::string("cannot write the PNG: ") + e.what());
  }
  return ok_status();
}

}  // namespace haptoscope::features
