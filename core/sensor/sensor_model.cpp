#include "core/sensor/sensor_model.hpp"

#include <algorithm>
#include <cstddef>
#include <random>

namespace haptoscope::sensor {

double calibrated_signal(const SensorLayout& layout, const TactileImage& image, int j) {
  const std::size_t k = static_cast<std::size_t>(j);
  const double raw = static_cast<double>(image.signals.at(k));
  const double gain = k < layout.gain.size() ? layout.gain[k] : 1.0;
  return gain > 0.0 ? raw / gain : raw;
}

std::vector<ContactPoint> contact_points_local(const TactileImage& image, const SensorLayout& layout,
                                               const SensorModelParams& params,
                                               unsigned long long noise_seed) {
  std::vector<ContactPoint> points;
  const int n = static_cast<int>(std::min(image.signals.size(), layout.sensel_xy.size()));
  const double e_max = layout.e_max;
  const double z_max = layout.foam_thickness;
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  for (int j = 0; j < n; ++j) {
    const double e = calibrated_signal(layout, image, j);
    if (!(e > params.contact_threshold * e_max)) continue;  // non-contacting sensel (§3.3)
    const double z_star = z_max * (e_max - e) / e_max;      // Eq 3.1
    double z = z_star;
    if (params.sigma_sensel > 0.0) z = z_star + params.sigma_sensel * standard_normal(rng);  // Eq 3.2
    const Eigen::Vector2d& xy = layout.sensel_xy[static_cast<std::size_t>(j)];
    points.push_back(ContactPoint{j, Eigen::Vector3d(xy.x(), xy.y(), z)});
  }
  return points;
}

geometry::Cloud contact_points_world(const TactileImage& image, const SensorLayout& layout,
                                     const SensorModelParams& params, unsigned long long noise_seed) {
  const std::vector<ContactPoint> local = contact_points_local(image, layout, params, noise_seed);
  geometry::Cloud world;
  world.reserve(local.size());
  for (const ContactPoint& p : local) world.push_back(image.T_world_sensor * p.p_sensor);  // Eq 3.3
  return world;
}

}  // namespace haptoscope::sensor
