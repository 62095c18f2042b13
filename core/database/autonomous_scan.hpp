#pragma once
// Autonomous scanning of a CAD mesh (thesis §4.2, METHOD.md §3): the laser scanner is placed by the
// Widest Unexplored Cone around the cumulative scan cloud, with a random direction every
// `random_every`-th iteration to escape local minima, until the coverage stops improving.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/database/coverage.hpp"
#include "core/database/database_params.hpp"
#include "core/database/reachability.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::database {

struct ScanIteration {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // from the object centre to the scanner
  bool random = false;                                   // a random escape direction, not WUC
  int hits = 0;
  double coverage = 0.0;  // tracker share after this scan
};

struct AutonomousScan {
  geometry::Cloud points;      // every hit of every scan, in scan order
  geometry::Cloud viewpoints;  // per point: the scanner position that saw it
  std::vector<ScanIteration> iterations;
  [[nodiscard]] double coverage() const { return iterations.empty() ? 0.0 : iterations.back().coverage; }
};

// The sphere the scanner stands on: radius 2 s_objmax around the bounding-box centre, farther for
// objects whose bounding sphere (x fov_margin) would not fit 1.5 times inside.
[[nodiscard]] ScanSphere scan_sphere(const sim::Mesh& mesh, const ScanParams& params);

// The final coverage test, for the stopping rule: the tracker counts a sample covered when a raw hit
// lies within the coverage distance, but the figure that is reported tests the merged (voxel
// centroid) cloud, which can lose samples that only grazing or sparse hits reach. When the tracker's
// rule would stop, `covered` (per tracker sample, from the scan so far) replaces the tracker's flags;
// scanning stops only when the eligible share of those reaches `target`, else it goes on aiming at the
// samples the final test misses until max_iterations (the view budget).
struct FinalCoverageCheck {
  double target = 0.98;
  std::function<std::vector<std::uint8_t>(const AutonomousScan& scan)> covered;
};

// The check the database uses: coverage of `samples` (kept by reference) within `distance` of the
// scan merged at voxel leaf `fine_leaf` (the fine cloud, as object_model reports it).
[[nodiscard]] FinalCoverageCheck merged_coverage_check(const geometry::Cloud& samples, double fine_leaf,
                                                       double distance, double target);

// Scans `caster`'s mesh. `tracker` measures coverage for the stopping rule; `seed` feeds the random
// directions and jitter (derive_seed(seed, purpose, iteration)). With `reach` (over the tracker's
// samples; the tracker's eligible samples should be the reachable ones), aimed escapes pick a
// reachable uncovered sample and a viewpoint known to see it; without, a random uncovered sample and
// up to 256 random sight-line rays.
[[nodiscard]] AutonomousScan scan_autonomously(const sim::RayCaster& caster, const ScanParams& params,
                                               CoverageTracker& tracker, std::uint64_t seed,
                                               const Reachability* reach = nullptr,
                                               const FinalCoverageCheck* check = nullptr);

}  // namespace haptoscope::database
