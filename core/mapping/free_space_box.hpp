#pragma once
// The box B the free-space cloud is taken from (Eq 3.4, thesis §3.5).

#include "core/geometry/pose.hpp"

namespace haptoscope::mapping {

struct Box {
  geometry::Vec3 center = geometry::Vec3::Zero();  // centroid of PC_cum,t
  geometry::Vec3 size = geometry::Vec3::Zero();    // {B_x, B_y, B_z} (m)
  [[nodiscard]] geometry::Vec3 min() const { return center - 0.5 * size; }
  [[nodiscard]] geometry::Vec3 max() const { return center + 0.5 * size; }
  [[nodiscard]] bool empty() const { return !(size.array() > 0.0).all(); }
  [[nodiscard]] bool contains(const geometry::Vec3& p) const {
    return (p.array() >= min().array()).all() && (p.array() <= max().array()).all();
  }
};

// Eq 3.4: B_x = B^cont_x + 2 s_objmax (same for y, z), B^cont the axis-aligned bounding box of the
// cumulative cloud, B centred at the cloud's centroid (not at the centre of B^cont). An empty cloud
// (or one without finite points) gives an empty box.
[[nodiscard]] Box free_space_box(const geometry::Cloud& contact_cloud, double s_objmax);

}  // namespace haptoscope::mapping
