#include "core/geometry/distance_field.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

namespace haptoscope::geometry {

namespace {

bool valid_params(const DistanceFieldParams& p) {
  return std::isfinite(p.resolution) && p.resolution > 0.0 && std::isfinite(p.margin) && p.margin >= 0.0 &&
         std::isfinite(p.max_distance) && p.max_distance > 0.0;
}

int build_threads(int requested, int slices) {
  int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(n, 1, std::max(1, slices));
}

std::uint16_t quantise(double d, double max_distance) {
  const double q = std::min(d, max_distance) / max_distance * DistanceField::kLevels;
  return static_cast<std::uint16_t>(std::lround(q));
}

}  // namespace

DistanceField::DistanceField(const Cloud& points, const DistanceFieldParams& params)
    : DistanceField(KdTree(points), params) {}

DistanceField::DistanceField(const KdTree& tree, const DistanceFieldParams& params) : params_(params) {
  const Cloud& points = tree.points();
  if (points.empty() || !valid_params(params)) return;

  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = lo.array() - params.margin;
  const Eigen::Vector3d extent = (hi - lo).array() + 2.0 * params.margin;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(2, static_cast<int>(std::ceil(extent[a] / params.resolution - 1e-9)) + 1);
  }
  const std::size_t nx = static_cast<std::size_t>(dims_.x());
  const std::size_t slice = nx * static_cast<std::size_t>(dims_.y());
  values_.assign(slice * static_cast<std::size_t>(dims_.z()), 0);

  // One exact nearest-point query per node, z-slices handed out to the threads.
  std::atomic<int> next_slice{0};
  auto work = [&] {
    for (int z = next_slice++; z < dims_.z(); z = next_slice++) {
      std::uint16_t* out = values_.data() + slice * static_cast<std::size_t>(z);
      // Each query is seeded with the previous node's nearest point (exact either way, see KdTree):
      // the seed is at most one cell farther than the answer, so the search is bounded from the start.
      int row_hint = -1;
      for (int y = 0; y < dims_.y(); ++y) {
        int hint = row_hint;
        for (int x = 0; x < dims_.x(); ++x) {
          const Vec3 node = origin_ + params_.resolution * Eigen::Vector3d(x, y, z);
          const Neighbour n = tree.nearest(node, hint);
          hint = n.index;
          if (x == 0) row_hint = n.index;
          *out++ = quantise(n.distance, params_.max_distance);
        }
      }
    }
  };
  const int n_threads = build_threads(params.threads, dims_.z());
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

double DistanceField::max_error_inside() const {
  return params_.resolution * std::sqrt(3.0) / 2.0 + 0.5 * quantisation_step() + 1e-9;
}

bool DistanceField::contains(const Vec3& p) const {
  if (empty()) return false;
  const Eigen::Vector3d hi = box_max();
  return (p.array() >= origin_.array()).all() && (p.array() <= hi.array()).all();
}

bool DistanceField::assign(const DistanceFieldParams& params, const Eigen::Vector3d& origin,
                           const Eigen::Vector3i& dims, std::vector<std::uint16_t> values) {
  if (!valid_params(params) || !origin.allFinite() || (dims.array() < 2).any()) return false;
  const std::size_t n = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                        static_cast<std::size_t>(dims.z());
  if (values.size() != n) return false;
  params_ = params;
  origin_ = origin;
  dims_ = dims;
  values_ = std::move(values);
  return true;
}

}  // namespace haptoscope::geometry
