#include "core/geometry/point_grid.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::geometry {

namespace {
constexpr int kMaxCellsPerAxis = 1024;
}

PointGrid::PointGrid(std::span<const Vec3> points, double cell) : points_(points) {
  if (points.empty() || !(cell > 0.0) || !std::isfinite(cell)) return;
  bool any = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  for (const Vec3& p : points) {
    if (!p.allFinite()) continue;
    lo = any ? lo.cwiseMin(p) : p;
    hi = any ? hi.cwiseMax(p) : p;
    any = true;
  }
  if (!any) return;
  // A huge extent would make huge grids: coarsen the cells instead (the result does not change).
  const double extent = (hi - lo).maxCoeff();
  cell_ = std::max(cell, extent / (kMaxCellsPerAxis - 1));
  origin_ = lo;
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor((hi[a] - lo[a]) / cell_)) + 1;
  const auto cell_of = [&](const Vec3& p) {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / cell_)), 0, dims_[a] - 1);
    return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(dims_.y()) +
            static_cast<std::size_t>(c.y())) *
               static_cast<std::size_t>(dims_.x()) +
           static_cast<std::size_t>(c.x());
  };
  const std::size_t n_cells = static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y()) *
                              static_cast<std::size_t>(dims_.z());
  cell_start_.assign(n_cells + 1, 0);
  for (const Vec3& p : points)
    if (p.allFinite()) ++cell_start_[cell_of(p) + 1];
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  indices_.resize(static_cast<std::size_t>(cell_start_[n_cells]));
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)  // ascending i: each cell's list is ascending
    if (points[i].allFinite())
      indices_[static_cast<std::size_t>(fill[cell_of(points[i])]++)] = static_cast<int>(i);
}

void PointGrid::candidates(const Vec3& centre, double radius, std::vector<int>& out) const {
  out.clear();
  if (cell_start_.empty() || !(radius >= 0.0) || !centre.allFinite()) return;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((centre[a] - radius - origin_[a]) / cell_);
    const double h = std::floor((centre[a] + radius - origin_[a]) / cell_);
    if (h < 0.0 || l > dims_[a] - 1) return;  // the sphere misses the grid
    lo[a] = static_cast<int>(std::max(l, 0.0));
    hi[a] = static_cast<int>(std::min(h, static_cast<double>(dims_[a] - 1)));
  }
  const double r_sq = radius * radius;
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::size_t row =
          (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(y)) *
          static_cast<std::size_t>(dims_.x());
      for (std::size_t c = row + static_cast<std::size_t>(lo[0]); c <= row + static_cast<std::size_t>(hi[0]);
           ++c)
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int i = indices_[static_cast<std::size_t>(k)];
          if ((points_[static_cast<std::size_t>(i)] - centre).squaredNorm() <= r_sq) out.push_back(i);
        }
    }
  std::sort(out.begin(), out.end());
}

}  // namespace haptoscope::geometry
