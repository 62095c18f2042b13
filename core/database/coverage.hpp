#pragma once
// Scan coverage: the share of the mesh surface area within `distance` of a scanned point, measured
// with area-weighted surface samples (each sample stands for total_area / N of the surface).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::database {

// `count` area-weighted samples of the surface from a seeded stream.
[[nodiscard]] geometry::Cloud coverage_samples(const sim::Mesh& mesh, int count, std::uint64_t seed);

// The covered share of `samples` against a k-d tree of the scanned cloud (the reported figure).
[[nodiscard]] double coverage_share(const geometry::Cloud& samples, const geometry::KdTree& cloud_tree,
                                    double distance);

// Incremental coverage while scanning (the stopping rule): a hash grid of cell `distance` over the
// samples; each added point marks the samples within `distance` as covered.
class CoverageTracker {
 public:
  CoverageTracker(geometry::Cloud samples, double distance);
  double add(const geometry::Cloud& points);  // returns the covered share after adding
  [[nodiscard]] double share() const;

 private:
  [[nodiscard]] std::uint64_t key(long long x, long long y, long long z) const;
  geometry::Cloud samples_;
  double distance_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<std::uint8_t> covered_;
  std::size_t covered_count_ = 0;
};

}  // namespace haptoscope::database
