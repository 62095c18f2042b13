#include "core/sim/pad_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sim/grasp.hpp"

namespace haptoscope::sim {

std::optional<PadPress> press_pad(const sensor::SensorLayout& layout, const geometry::Pose& start,
                                  const RayCaster& object, double max_travel, double target_compression) {
  if (!(target_compression > 0.0 && target_compression <= 1.0) || !(max_travel >= 0.0)) return std::nullopt;
  const double z_max = layout.foam_thickness;
  const Eigen::Vector3d normal = start.linear().col(2);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& xy : layout.sensel_xy) {
    const Eigen::Vector3d base = start * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    if (auto hit = object.cast(base, normal, max_travel + z_max)) nearest = std::min(nearest, hit->t);
  }
  if (!std::isfinite(nearest)) return std::nullopt;
  const double travel = std::min(max_travel, nearest - z_max * (1.0 - target_compression));
  if (travel < 0.0) return std::nullopt;
  PadPress press;
  press.travel = travel;
  press.T_world_pad = start;
  press.T_world_pad.translation() += normal * travel;
  return press;
}

int pad_contact_sensels(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                        const RayCaster& object, double threshold) {
  const std::vector<double> c = pad_compressions(layout, T_world_pad, object);
  return static_cast<int>(std::count_if(c.begin(), c.end(), [&](double v) { return v > threshold; }));
}

}  // namespace haptoscope::sim
