#pragma once
// Writes contact clouds as ASCII PLY or PCD (v0.7) with the acquisition step per point, so that
// CloudCompare, MeshLab or PCL can open them.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::app {

struct PointCloudExport {
  geometry::Cloud points;
  std::vector<int> step;  // acquisition step of each point
};

[[nodiscard]] Status write_point_cloud(const std::string& path, const std::string& format,
                                       const PointCloudExport& cloud);

}  // namespace haptoscope::app
