#pragma once

#include "core/geometry/pose.hpp"

namespace haptoscope::geometry {

// Voxel-grid filter: one point (the centroid of its members) per occupied cube of side `leaf` (m).
// Output order is deterministic (sorted by voxel key).
[[nodiscard]] Cloud voxel_grid_filter(const Cloud& cloud, double leaf);

}  // namespace haptoscope::geometry
