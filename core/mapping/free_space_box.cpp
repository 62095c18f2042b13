#include "core/mapping/free_space_box.hpp"

#include <limits>

namespace haptoscope::mapping {

Box free_space_box(const geometry::Cloud& contact_cloud, double s_objmax) {
  geometry::Vec3 lo = geometry::Vec3::Constant(std::numeric_limits<double>::infinity());
  geometry::Vec3 hi = -lo;
  geometry::Vec3 sum = geometry::Vec3::Zero();
  std::size_t n = 0;
  for (const geometry::Vec3& p : contact_cloud) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    sum += p;
    ++n;
  }
  Box box;
  if (n == 0) return box;
  box.center = sum / static_cast<double>(n);
  box.size = (hi - lo).array() + 2.0 * s_objmax;  // Eq 3.4a-c
  return box;
}

}  // namespace haptoscope::mapping
