#include "core/sim/gripper_body.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::sim {

namespace {

// n + 1 evenly spaced values over [lo, hi] with a step of at most `spacing`.
std::vector<double> grid_1d(double lo, double hi, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / spacing - 1e-9)));
  std::vector<double> values;
  for (int i = 0; i <= n; ++i) values.push_back(lo + (hi - lo) * i / n);
  return values;
}

}  // namespace

std::vector<Eigen::Vector3d> link_box_samples(const GripperGeometry& geometry, int link, double spacing,
                                              bool surface_only) {
  const double length = link == 0 ? geometry.proximal_length : geometry.distal_length;
  const std::vector<double> xs = grid_1d(-0.5 * length, 0.5 * length, spacing);
  const std::vector<double> ys = grid_1d(-0.5 * geometry.link_width, 0.5 * geometry.link_width, spacing);
  const std::vector<double> zs = grid_1d(-geometry.link_thickness, 0.0, spacing);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (std::size_t k = 0; k < ys.size(); ++k) {
      for (std::size_t m = 0; m < zs.size(); ++m) {
        const bool on_face =
            i == 0 || i + 1 == xs.size() || k == 0 || k + 1 == ys.size() || m == 0 || m + 1 == zs.size();
        if (surface_only && !on_face) continue;
        points.emplace_back(xs[i], ys[k], zs[m]);
      }
    }
  }
  return points;
}

std::vector<Eigen::Vector3d> palm_samples(const GripperGeometry& geometry, double spacing) {
  const double r = geometry.palm_radius;
  std::vector<Eigen::Vector3d> points;
  for (double x : grid_1d(-r, r, spacing))
    for (double y : grid_1d(-r, r, spacing))
      if (x * x + y * y <= r * r) points.emplace_back(x, y, 0.0);
  return points;
}

}  // namespace haptoscope::sim
