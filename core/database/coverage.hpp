#pragma once
// Scan coverage: the share of the mesh surface area within `distance` of a scanned point, measured
// with area-weighted surface samples (each sample stands for total_area / N of the surface).

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/common/rng.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/sim/mesh.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::database {

// `count` area-weighted samples of the surface from a seeded stream (with their triangle normals).
[[nodiscard]] std::vector<sim::SurfaceSample> coverage_surface_samples(const sim::Mesh& mesh, int count,
                                                                       std::uint64_t seed);
// The same samples' points.
[[nodiscard]] geometry::Cloud coverage_samples(const sim::Mesh& mesh, int count, std::uint64_t seed);

// Per sample: 1 when a point of the scanned cloud lies within `distance` (the final figure's test).
[[nodiscard]] std::vector<std::uint8_t> covered_samples(const geometry::Cloud& samples,
                                                        const geometry::KdTree& cloud_tree, double distance);

// The covered share of `samples` against a k-d tree of the scanned cloud (the reported figure).
[[nodiscard]] double coverage_share(const geometry::Cloud& samples, const geometry::KdTree& cloud_tree,
                                    double distance);

// Incremental coverage while scanning (the stopping rule): a hash grid of cell `distance` over the
// samples; each added point marks the samples within `distance` as covered.
class CoverageTracker {
 public:
  CoverageTracker(geometry::Cloud samples, double distance);
  double add(const geometry::Cloud& points);  // returns the covered share after adding
  // Restricts view planning to the samples marked 1 (the reachable ones; one flag per sample):
  // gain(), eligible_share() and random_uncovered() then count only those. Default: all samples.
  void set_eligible(std::vector<std::uint8_t> eligible);
  // Replaces the covered flags (one per sample) with those of another measure, e.g. the final test on
  // the merged cloud (covered_samples): samples that the merge leaves uncovered become targets again.
  void set_covered(const std::vector<std::uint8_t>& covered);
  // The share of the eligible samples that `points` would add, without adding them (view planning).
  [[nodiscard]] double gain(const geometry::Cloud& points) const;
  [[nodiscard]] double share() const;           // covered samples / all samples
  [[nodiscard]] double eligible_share() const;  // covered eligible samples / eligible samples
  // A uniformly chosen eligible sample not yet covered, by index (view planning); nullopt when all
  // eligible samples are covered.
  [[nodiscard]] std::optional<std::size_t> random_uncovered(Rng& rng) const;
  [[nodiscard]] const Eigen::Vector3d& sample(std::size_t index) const { return samples_[index]; }

 private:
  [[nodiscard]] std::uint64_t key(long long x, long long y, long long z) const;
  // Calls f(sample index) for every uncovered sample within distance_ of a point (repeats possible).
  template <class F>
  void for_each_uncovered_near(const geometry::Cloud& points, F&& f) const;
  geometry::Cloud samples_;
  double distance_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<std::uint8_t> covered_;
  std::size_t covered_count_ = 0;
  std::vector<std::uint8_t> eligible_;  // empty: every sample is eligible
  std::size_t eligible_count_ = 0, eligible_covered_ = 0;
  mutable std::vector<std::uint32_t> stamp_;  // gain(): per-sample mark of the current call
  mutable std::uint32_t stamp_value_ = 0;
};

}  // namespace haptoscope::database
