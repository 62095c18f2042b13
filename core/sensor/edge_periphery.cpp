#include "core/sensor/edge_periphery.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::sensor {

double inward_compression_rise(const std::vector<double>& compression, const SensorLayout& layout,
                               const TactileEdge2d& edge, int distance) {
  const int rows = layout.rows, cols = layout.cols;
  if (rows <= 0 || cols <= 0 || compression.size() != static_cast<std::size_t>(rows) * cols) return 0.0;
  const auto at = [&](int r, int c) {  // replicated border
    r = std::clamp(r, 0, rows - 1);
    c = std::clamp(c, 0, cols - 1);
    return compression[static_cast<std::size_t>(r * cols + c)];
  };
  double sum = 0.0;
  int n = 0;
  for (const int s : edge.sensels) {
    if (s < 0 || s >= rows * cols) continue;
    const int r0 = s / cols, c0 = s % cols;
    const double g_r = (at(r0 + 1, c0 - 1) + 2.0 * at(r0 + 1, c0) + at(r0 + 1, c0 + 1)) -
                       (at(r0 - 1, c0 - 1) + 2.0 * at(r0 - 1, c0) + at(r0 - 1, c0 + 1));
    const double g_c = (at(r0 - 1, c0 + 1) + 2.0 * at(r0, c0 + 1) + at(r0 + 1, c0 + 1)) -
                       (at(r0 - 1, c0 - 1) + 2.0 * at(r0, c0 - 1) + at(r0 + 1, c0 - 1));
    const double g = std::hypot(g_r, g_c);
    if (!(g > 1e-12)) continue;
    const int r = static_cast<int>(std::lround(r0 + distance * g_r / g));
    const int c = static_cast<int>(std::lround(c0 + distance * g_c / g));
    if (r < 0 || r >= rows || c < 0 || c >= cols) continue;
    sum += compression[static_cast<std::size_t>(r * cols + c)] - compression[static_cast<std::size_t>(s)];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

std::vector<TactileEdge2d> drop_contact_peripheries(std::vector<TactileEdge2d> edges,
                                                    const std::vector<double>& compression,
                                                    const SensorLayout& layout, double max_rise) {
  if (max_rise >= 1.0) return edges;
  std::erase_if(edges, [&](const TactileEdge2d& e) {
    return inward_compression_rise(compression, layout, e) > max_rise;
  });
  return edges;
}

std::vector<TactileEdge2d> detect_edges_without_peripheries(const TactileImage& image,
                                                            const SensorLayout& layout,
                                                            const EdgeDetectionParams& params,
                                                            double max_rise) {
  const std::vector<double> c = compression_image(image, layout, params.contact_threshold);
  return drop_contact_peripheries(detect_edges(c, layout, params), c, layout, max_rise);
}

}  // namespace haptoscope::sensor
