#include "core/database/range_scanner.hpp"

#include <cmath>
#include <numbers>

namespace haptoscope::database {

double covering_half_fov(double radius, double distance) {
  if (distance <= radius) return std::numbers::pi / 2.0;
  return std::asin(radius / distance);
}

geometry::Cloud range_scan(const sim::RayCaster& caster, const ScannerView& view) {
  geometry::Cloud hits;
  const Eigen::Vector3d axis = view.target - view.position;
  if (!(axis.norm() > 0.0) || view.rays_per_side < 1) return hits;
  const Eigen::Matrix3d R = geometry::frame_with_z_axis(axis.normalized());
  const Eigen::Vector3d ex = R.col(0), ey = R.col(1), ez = R.col(2);
  // Square image plane at unit depth spanning [-tan(half_fov), tan(half_fov)] on both axes.
  const double half = std::tan(std::min(view.half_fov, 1.5));
  const int n = view.rays_per_side;
  hits.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) / 2);
  for (int row = 0; row < n; ++row) {
    const double v = ((row + 0.5 + view.jitter.y()) / n * 2.0 - 1.0) * half;
    for (int col = 0; col < n; ++col) {
      const double u = ((col + 0.5 + view.jitter.x()) / n * 2.0 - 1.0) * half;
      const Eigen::Vector3d dir = (ez + u * ex + v * ey).normalized();
      if (auto hit = caster.cast(view.position, dir)) hits.push_back(hit->point);
    }
  }
  return hits;
}

}  // namespace haptoscope::database
