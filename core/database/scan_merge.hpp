#pragma once
// Merging the scans with a voxel grid (thesis §4.2: "filtering with a Voxel grid to eliminate
// overlapping points"), keeping for every merged point the mean direction towards the scanners that
// saw it, so that normals can be oriented outwards (towards the scanner).

#include "core/geometry/pose.hpp"

namespace haptoscope::database {

struct MergedCloud {
  geometry::Cloud points;     // one centroid per occupied voxel, sorted by voxel key
  geometry::Cloud view_dirs;  // unit mean of (scanner - hit) over the voxel's members
};

// `viewpoints[i]` is the scanner position of `points[i]`. Deterministic for a given input.
[[nodiscard]] MergedCloud voxel_merge(const geometry::Cloud& points, const geometry::Cloud& viewpoints,
                                      double leaf);

// Viewpoints for features::estimate_normals: each point moved 10 cm along its view direction.
[[nodiscard]] geometry::Cloud viewpoints_of(const MergedCloud& cloud);

}  // namespace haptoscope::database
