#include "core/features/tactile_edge_figure.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace haptoscope::features {

namespace {

constexpr int kMargin = 10;
constexpr int kTitleHeight = 36;

}  // namespace

Status write_tactile_edge_figure(const std::string& path, const std::vector<TactileEdgePanel>& panels,
                                 int cell) {
  if (panels.empty()) return make_error(path, "panels", "no Tactile Image to draw");
  int width = kMargin, height = 0;
  for (const TactileEdgePanel& p : panels) {
    const std::size_t n = static_cast<std::size_t>(p.layout.rows * p.layout.cols);
    if (p.layout.rows <= 0 || p.layout.cols <= 0 || p.compression.size() != n)
      return make_error(path, p.title,
                        "compression image does not match the sensor layout (" +
                            std::to_string(p.compression.size()) + " values for " + std::to_string(n) +
                            " sensels)");
    width += p.layout.cols * cell + kMargin;
    height = std::max(height, p.layout.rows * cell);
  }
  height += kTitleHeight + 2 * kMargin;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int x0 = kMargin;
  for (const TactileEdgePanel& p : panels) {
    const int y0 = kTitleHeight + kMargin;
    // Title: up to two lines split at the first space after 12 characters.
    std::string first = p.title, second;
    if (const std::size_t cut = p.title.find(' ', 12); cut != std::string::npos) {
      first = p.title.substr(0, cut);
      second = p.title.substr(cut + 1);
    }
    cv::putText(image, first, {x0, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(image, second, {x0, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    auto cell_rect = [&](int j) {
      return cv::Rect(x0 + (j % p.layout.cols) * cell, y0 + (j / p.layout.cols) * cell, cell, cell);
    };
    for (int j = 0; j < p.layout.rows * p.layout.cols; ++j) {
      const double c = std::clamp(p.compression[static_cast<std::size_t>(j)], 0.0, 1.0);
      const int v = c > 0.0 ? static_cast<int>(std::lround(60 + 195 * c)) : 0;
      cv::rectangle(image, cell_rect(j), cv::Scalar(v, v, v), cv::FILLED);
      cv::rectangle(image, cell_rect(j), cv::Scalar(90, 90, 90), 1);
    }
    for (const sensor::TactileEdge2d& e : p.edges) {
      for (int j : e.sensels) {
        const cv::Rect r = cell_rect(j);
        cv::rectangle(image, {r.x + 2, r.y + 2, r.width - 4, r.height - 4}, cv::Scalar(40, 40, 230),
                      cv::FILLED);
      }
    }
    for (const sensor::TactileEdge2d& e : p.edges) {
      for (const sensor::EdgeEndPoint2d& end : e.end_points) {
        const cv::Rect r = cell_rect(end.sensel);
        const cv::Point centre(r.x + r.width / 2, r.y + r.height / 2);
        // Pad x runs along rows (down the image), y along columns (to the right).
        const cv::Point tip(centre.x + static_cast<int>(std::lround(end.direction.y() * 3 * cell)),
                            centre.y + static_cast<int>(std::lround(end.direction.x() * 3 * cell)));
        cv::line(image, centre, tip, cv::Scalar(0, 200, 255), 2, cv::LINE_AA);
        cv::circle(image, centre, cell / 3, cv::Scalar(60, 200, 60), cv::FILLED, cv::LINE_AA);
      }
    }
    x0 += p.layout.cols * cell + kMargin;
  }
  try {
    if (!cv::imwrite(path, image)) return make_error(path, "", "could not write the PNG");
  } catch (const cv::Exception& e) {
    return make_error(path, "", std::string("could not write the PNG: ") + e.what());
  }
  return ok_status();
}

}  // namespace haptoscope::features
