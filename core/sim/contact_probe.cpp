#include "core/sim/contact_probe.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::sim {

namespace {

// A direction unlikely to run along mesh edges or faces of axis-aligned test shapes.
const Eigen::Vector3d kProbeDirection = Eigen::Vector3d(0.267, 0.535, 0.802).normalized();

// True when the first surface along the ray is crossed from behind (the origin is inside).
bool first_hit_is_back_face(const RayCaster& object, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& dir) {
  const std::optional<RayHit> hit = object.cast(origin, dir);
  return hit && hit->normal.dot(dir) > 0.0;
}

}  // namespace

bool Bounds::touches_ball(const Eigen::Vector3d& c, double r) const {
  if ((lo.array() > hi.array()).any()) return false;
  const Eigen::Vector3d nearest = c.cwiseMax(lo).cwiseMin(hi);
  return (nearest - c).squaredNorm() <= r * r;
}

Bounds mesh_bounds(const Mesh& mesh) {
  Bounds b;
  if (mesh.vertices.empty()) return b;
  b.lo = b.hi = mesh.vertices.front();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

bool inside_object(const RayCaster& object, const Eigen::Vector3d& p) {
  return first_hit_is_back_face(object, p, kProbeDirection) ||
         first_hit_is_back_face(object, p, -kProbeDirection);
}

double surface_height(const RayCaster& object, const Eigen::Vector3d& base, const Eigen::Vector3d& normal,
                      double z_max) {
  // Backward check: the base inside the object is full compression.
  if (first_hit_is_back_face(object, base, -normal)) return 0.0;
  const std::optional<RayHit> hit = object.cast(base, normal);
  if (!hit) return z_max;
  if (hit->normal.dot(normal) > 0.0) return 0.0;  // leaving the object first: the base is inside
  return std::min(hit->t, z_max);
}

double pad_reach(const sensor::SensorLayout& layout) {
  const double half_x = 0.5 * layout.rows * layout.pitch_row;
  const double half_y = 0.5 * layout.cols * layout.pitch_col;
  return std::sqrt(half_x * half_x + half_y * half_y + layout.foam_thickness * layout.foam_thickness) + 1e-3;
}

std::vector<double> pad_compressions_within(const sensor::SensorLayout& layout,
                                            const geometry::Pose& T_world_pad, const RayCaster& object,
                                            const Bounds& bounds) {
  std::vector<double> compressions(layout.sensel_xy.size(), 0.0);
  if (!bounds.touches_ball(T_world_pad.translation(), pad_reach(layout))) return compressions;
  const double z_max = layout.foam_thickness;
  const Eigen::Vector3d normal = T_world_pad.linear().col(2);
  for (std::size_t j = 0; j < layout.sensel_xy.size(); ++j) {
    const Eigen::Vector3d base =
        T_world_pad * Eigen::Vector3d(layout.sensel_xy[j].x(), layout.sensel_xy[j].y(), 0.0);
    compressions[j] = 1.0 - surface_height(object, base, normal, z_max) / z_max;
  }
  return compressions;
}

}  // namespace haptoscope::sim
