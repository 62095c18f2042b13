#include "core/geometry/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>

namespace haptoscope::geometry {

Cloud voxel_grid_filter(const Cloud& cloud, double leaf) {
  if (leaf <= 0.0) return cloud;
  using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t>;
  std::map<Key, std::pair<Vec3, int>> cells;
  for (const Vec3& p : cloud) {
    if (!p.allFinite()) continue;
    const Key key{static_cast<std::int64_t>(std::floor(p.x() / leaf)),
                  static_cast<std::int64_t>(std::floor(p.y() / leaf)),
                  static_cast<std::int64_t>(std::floor(p.z() / leaf))};
    auto& cell = cells[key];
    if (cell.second == 0) cell.first = Vec3::Zero();
    cell.first += p;
    ++cell.second;
  }
  Cloud out;
  out.reserve(cells.size());
  for (const auto& [key, cell] : cells) out.push_back(cell.first / cell.second);
  return out;
}

}  // namespace haptoscope::geometry
