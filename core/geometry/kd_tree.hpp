#pragma once
// k-d tree over 3-D points (nanoflann, kept out of this header) with exact nearest / k-nearest /
// radius queries. Queries are const and thread-safe; results are sorted by (distance, index) so
// ties come out in a deterministic order.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::geometry {

struct Neighbour {
  int index = -1;         // into the cloud the tree was built on
  double distance = 0.0;  // Euclidean (not squared)
};

class KdTree {
 public:
  KdTree();                       // empty tree
  explicit KdTree(Cloud points);  // takes ownership of the points
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  [[nodiscard]] const Cloud& points() const;
  [[nodiscard]] std::size_t size() const { return points().size(); }
  [[nodiscard]] bool empty() const { return points().empty(); }

  // Nearest point; {-1, +infinity} on an empty tree.
  [[nodiscard]] Neighbour nearest(const Vec3& query) const;
  // Exact nearest point, seeded with a candidate (e.g. the answer for a nearby query): its distance
  // bounds the search from the start, which is much faster for queries far from the cloud. The
  // distance is the same as nearest()'s; among equidistant points the hint wins. An out-of-range
  // hint falls back to nearest().
  [[nodiscard]] Neighbour nearest(const Vec3& query, int hint) const;
  // The nearest point if its distance is <= max_distance, else {-1, +infinity}: the bound prunes the
  // search from the start, so a query far from the cloud visits almost nothing (ICP drops such pairs
  // anyway). The hint (any index, or -1) seeds the search when it is within the bound; among
  // equidistant points the hint wins.
  [[nodiscard]] Neighbour nearest_within(const Vec3& query, double max_distance, int hint = -1) const;
  // min(k, size()) nearest points sorted by distance; empty for k <= 0 or an empty tree.
  [[nodiscard]] std::vector<Neighbour> k_nearest(const Vec3& query, int k) const;
  // All points with distance <= radius, sorted by distance; empty for radius < 0 or an empty tree.
  [[nodiscard]] std::vector<Neighbour> within_radius(const Vec3& query, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptoscope::geometry
