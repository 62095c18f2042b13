// Signal generation for one pad (simulate_pad, pad_compressions) and single-sensor free-space rays.

#include <algorithm>
#include <random>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sim/contact_probe.hpp"
#include "core/sim/grasp.hpp"

namespace haptoscope::sim {

std::vector<double> pad_compressions(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                                     const RayCaster& object) {
  return pad_compressions_within(layout, T_world_pad, object, mesh_bounds(object.mesh()));
}

sensor::TactileImage simulate_pad(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                                  const RayCaster& object, const SenselNoise& noise, Rng& rng) {
  sensor::TactileImage image;
  image.sensor_id = layout.id;
  image.T_world_sensor = T_world_pad;  // the TRUE pose; the recorder replaces it with the believed one
  const std::size_t n = layout.sensel_xy.size();
  image.signals.resize(n);
  const double z_max = layout.foam_thickness;
  const Eigen::Vector3d normal = T_world_pad.linear().col(2);
  // The foam (plus the x/y noise shift) cannot reach the object: skip the rays, keep the draws.
  const double margin = 4.0 * std::max(noise.sigma_x, noise.sigma_y);
  const bool may_touch =
      mesh_bounds(object.mesh()).touches_ball(T_world_pad.translation(), pad_reach(layout) + margin);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  for (std::size_t j = 0; j < n; ++j) {
    // Four draws per sensel whatever the sigmas, so that streams stay aligned across presets.
    const double nx = standard_normal(rng);
    const double ny = standard_normal(rng);
    const double nz = standard_normal(rng);
    const double ne = standard_normal(rng);
    double height = z_max;
    if (may_touch) {
      // x/y noise: the sensel samples the surface at a shifted point of the pad plane.
      const Eigen::Vector3d base_local(layout.sensel_xy[j].x() + noise.sigma_x * nx,
                                       layout.sensel_xy[j].y() + noise.sigma_y * ny, 0.0);
      height = surface_height(object, T_world_pad * base_local, normal, z_max);
    }
    // z noise perturbs the measured contact height of a contacting sensel.
    if (height < z_max) height += noise.sigma_z * nz;
    const double compression = std::clamp(1.0 - height / z_max, 0.0, 1.0);
    const double gain = j < layout.gain.size() ? layout.gain[j] : 1.0;
    const double signal =
        sensor::signal_at(layout.curve, compression) + noise.signal_sigma * layout.e_max * ne;
    image.signals[j] = static_cast<float>(std::max(0.0, gain * signal));
  }
  return image;
}

void sensel_free_rays(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                      const std::vector<double>& compressions, double ray_length,
                      std::vector<Eigen::Vector3f>& origins, std::vector<Eigen::Vector3f>& ends) {
  const Eigen::Vector3d normal = T_world_pad.linear().col(2);
  const double z_max = layout.foam_thickness;
  for (std::size_t j = 0; j < layout.sensel_xy.size(); ++j) {
    const Eigen::Vector3d base =
        T_world_pad * Eigen::Vector3d(layout.sensel_xy[j].x(), layout.sensel_xy[j].y(), 0.0);
    const bool contact = j < compressions.size() && compressions[j] > 0.0;
    origins.push_back((base - ray_length * normal).cast<float>());
    ends.push_back((contact ? base : Eigen::Vector3d(base + z_max * normal)).cast<float>());
  }
}

}  // namespace haptoscope::sim
