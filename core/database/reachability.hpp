#pragma once
// Reachable surface: the share of the mesh surface that a scanner outside the object can see at all.
// A surface sample is reachable when the segment from it to at least one of a dense, fixed set of
// viewpoints on the scanner sphere is free of other surface (beyond a small numerical clearance at the
// sample): the sample is directly visible from there.
// Inner shells, faces between touching parts and closed interiors are not: no scanner (and no tactile
// sensor) can reach them, so the coverage target is checked on the reachable surface
// (docs/database.md, "Coverage").

#include <cstdint>
#include <optional>
#include <vector>

#include "core/common/rng.hpp"
#include "core/sim/ray_caster.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::database {

// The sphere the scanner stands on (centre of the mesh bounding box, radius `distance`).
struct ScanSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double distance = 0.4;  // m
};

// `count` directions on the unit sphere, area-uniform, every prefix spread over the whole sphere (the
// R2 low-discrepancy sequence mapped to z = 2u - 1, phi = 2 pi v); deterministic, no random draws.
[[nodiscard]] std::vector<Eigen::Vector3d> viewpoint_directions(int count);

class Reachability {
 public:
  Reachability() = default;
  // A sample is reachable when the segment from it, beyond `tolerance` (a numerical clearance, so
  // that the sample's own and adjacent triangles do not block it), to a viewpoint is clear.
  // Tested in two tiers, each stopping at the first clear line: every sample tries the lines along
  // +-normal (a scanner far out on that line) and the first `coarse_viewpoints` directions (scanner at
  // centre + u * distance; every prefix of the sequence is spread over the sphere); a sample that none
  // of them sees is tried again when it lies within `grow_radius` of a reachable sample j, against the
  // `local_viewpoints` of all `viewpoints` directions nearest to the direction that sees j. This grows
  // the reachable region from the outside inwards (the insides of cups, necks and slits are reached
  // through their rims, and neighbours see out in similar directions); samples of closed inner shells
  // are settled by the first tier.
  Reachability(const sim::RayCaster& caster, const std::vector<sim::SurfaceSample>& samples,
               const ScanSphere& sphere, int viewpoints, int coarse_viewpoints, int local_viewpoints,
               double tolerance, double grow_radius);

  [[nodiscard]] std::size_t size() const { return reachable_.size(); }
  [[nodiscard]] bool reachable(std::size_t sample) const { return reachable_[sample] != 0; }
  [[nodiscard]] std::size_t reachable_count() const { return reachable_count_; }
  [[nodiscard]] double share() const;  // reachable samples / samples (0 with no samples)
  [[nodiscard]] const std::vector<std::uint8_t>& mask() const { return reachable_; }  // 1 = reachable
  [[nodiscard]] std::uint64_t rays() const { return rays_; }                          // occlusion tests made

  // A scanner direction (unit, from the centre) with a clear line of sight to reachable `sample`:
  // up to `tries` viewpoints from a random start are tested and the one facing the sample's surface
  // most squarely is kept (denser hits); the witness found at construction when none of them sees it.
  [[nodiscard]] Eigen::Vector3d sight_direction(const sim::RayCaster& caster, std::size_t sample, int tries,
                                                Rng& rng) const;

 private:
  // The scanner direction seeing `sample` along unit `d` when that line is clear.
  [[nodiscard]] std::optional<Eigen::Vector3d> clear_along(const sim::RayCaster& caster, std::size_t sample,
                                                           const Eigen::Vector3d& d) const;
  // The same for the viewpoint centre + directions_[v] * distance.
  [[nodiscard]] bool clear_to(const sim::RayCaster& caster, std::size_t sample, std::size_t v) const;
  std::vector<Eigen::Vector3d> points_, normals_;
  std::vector<Eigen::Vector3d> directions_;
  ScanSphere sphere_;
  double tolerance_ = 0.0;
  std::vector<std::uint8_t> reachable_;
  std::vector<Eigen::Vector3d> witness_;  // per reachable sample: a scanner direction that sees it
  std::size_t reachable_count_ = 0;
  mutable std::uint64_t rays_ = 0;
};

}  // namespace haptoscope::database
