#pragma once
// The sensor model (METHOD.md §1, thesis §3.3): Tactile Image -> contact points.

#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_types.hpp"

namespace haptoscope::sensor {

struct SensorModelParams {
  double contact_threshold = 0.1;  // sensel in contact iff e_j > contact_threshold * e_max
  double sigma_sensel = 0.0;       // Eq 3.2 standard deviation of z_j (m); 0 = use z*_j as is
};

struct ContactPoint {
  int sensel = 0;
  Eigen::Vector3d p_sensor;  // (x_j, y_j, z_j) in the pad frame (m)
};

// Gain-corrected signal of sensel j: raw / gain (the calibration table of §3.1).
[[nodiscard]] double calibrated_signal(const SensorLayout& layout, const TactileImage& image, int j);

// Eq 3.1 (and Eq 3.2 when sigma_sensel > 0 with the given rng seed): contact points in the pad frame,
// one per sensel with a calibrated signal e_j > contact_threshold * e_max, in sensel order. Signals past
// the peak of Fig. 3.4 are (as on the real sensor) read as a smaller compression. The layout's
// used_for_contact flag is not applied here: the caller chooses which pads feed the contact cloud.
[[nodiscard]] std::vector<ContactPoint> contact_points_local(const TactileImage& image,
                                                             const SensorLayout& layout,
                                                             const SensorModelParams& params,
                                                             unsigned long long noise_seed = 0);

// Eq 3.3: the same points in the world frame through image.T_world_sensor.
[[nodiscard]] geometry::Cloud contact_points_world(const TactileImage& image, const SensorLayout& layout,
                                                   const SensorModelParams& params,
                                                   unsigned long long noise_seed = 0);

}  // namespace haptoscope::sensor
