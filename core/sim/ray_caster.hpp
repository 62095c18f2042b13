#pragma once
// Ray casting against a triangle mesh (Embree 3 BVH, hits refined in double; see ray_caster.cpp).

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

struct RayHit {
  double t = 0.0;  // distance along the (unit) direction
  int triangle = -1;
  Eigen::Vector3d point;   // hit point
  Eigen::Vector3d normal;  // geometric normal of the hit triangle, unit, as wound
};

class RayCaster {
 public:
  // Builds the BVH over the mesh (the mesh is copied; degenerate triangles are never hit). Const
  // queries may run concurrently from any number of threads.
  explicit RayCaster(const Mesh& mesh);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  // Closest hit with t in (t_min, t_max] along origin + t * direction; direction must be unit length.
  // Hits both front and back faces.
  [[nodiscard]] std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                           double t_max = std::numeric_limits<double>::infinity(),
                                           double t_min = 0.0) const;

  // True when any hit exists in (t_min, t_max] (cheaper than cast).
  [[nodiscard]] bool occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                              double t_min = 0.0) const;

  [[nodiscard]] const Mesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reference: closest hit by testing every triangle (Moller-Trumbore). Used by tests and bench.
[[nodiscard]] std::optional<RayHit> cast_brute_force(const Mesh& mesh, const Eigen::Vector3d& origin,
                                                     const Eigen::Vector3d& direction,
                                                     double t_max = std::numeric_limits<double>::infinity(),
                                                     double t_min = 0.0);

}  // namespace haptoscope::sim
