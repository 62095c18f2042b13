#include "core/database/autonomous_scan.hpp"

#include <cmath>
#include <optional>
#include <random>

#include "core/common/rng.hpp"
#include "core/database/range_scanner.hpp"
#include "core/database/scan_merge.hpp"
#include "core/exploration/widest_unexplored_cone.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/geometry/voxel_grid.hpp"

namespace haptoscope::database {
namespace {

constexpr std::uint64_t kPurposeDirection = 0x5343414e44495231ull;  // "SCANDIR1"
constexpr std::uint64_t kPurposeJitter = 0x5343414e4a495431ull;     // "SCANJIT1"

Eigen::Vector3d random_unit(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Eigen::Vector3d v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-9) return v.normalized();
  }
}

Eigen::Vector3d centroid(const geometry::Cloud& c) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& p : c) s += p;
  return c.empty() ? s : Eigen::Vector3d(s / static_cast<double>(c.size()));
}

// A unit direction u such that the scanner at centre + u * distance sees `sample` unoccluded, found
// by up to 256 random rays from the sample (cheap occlusion tests; deep cavities need many); nullopt
// when none escapes (a hidden sample).
std::optional<Eigen::Vector3d> sight_line_direction(const sim::RayCaster& caster,
                                                    const Eigen::Vector3d& sample,
                                                    const Eigen::Vector3d& centre, double distance,
                                                    Rng& rng) {
  for (int k = 0; k < 256; ++k) {
    const Eigen::Vector3d d = random_unit(rng);
    // Where sample + t d leaves the scanner sphere |x - centre| = distance (t > 0).
    const Eigen::Vector3d o = sample - centre;
    const double b = o.dot(d), c = o.squaredNorm() - distance * distance;
    const double disc = b * b - c;
    if (disc < 0.0) continue;
    const double t = -b + std::sqrt(disc);
    if (t <= 0.0) continue;
    if (caster.occluded(sample, d, t, 1e-5)) continue;
    return Eigen::Vector3d((o + t * d).normalized());
  }
  return std::nullopt;
}

}  // namespace

FinalCoverageCheck merged_coverage_check(const geometry::Cloud& samples, double fine_leaf, double distance,
                                         double target) {
  FinalCoverageCheck check;
  check.target = target;
  check.covered = [&samples, fine_leaf, distance](const AutonomousScan& scan) {
    const MergedCloud fine = voxel_merge(scan.points, scan.viewpoints, fine_leaf);
    return covered_samples(samples, geometry::KdTree(fine.points), distance);
  };
  return check;
}

ScanSphere scan_sphere(const sim::Mesh& mesh, const ScanParams& params) {
  const sim::Aabb box = sim::bounding_box(mesh);
  const double radius = 0.5 * (box.hi - box.lo).norm() * params.fov_margin;
  // The scanner stands on the sphere of radius 2 s_objmax (METHOD.md §8), farther for huge objects.
  return {0.5 * (box.lo + box.hi), std::max(2.0 * params.s_objmax, 1.5 * radius)};
}

AutonomousScan scan_autonomously(const sim::RayCaster& caster, const ScanParams& params,
                                 CoverageTracker& tracker, std::uint64_t seed, const Reachability* reach,
                                 const FinalCoverageCheck* check) {
  AutonomousScan out;
  const sim::Aabb box = sim::bounding_box(caster.mesh());
  const ScanSphere sphere = scan_sphere(caster.mesh(), params);
  const Eigen::Vector3d centre = sphere.centre;
  const double distance = sphere.distance;
  const double half_fov = covering_half_fov(0.5 * (box.hi - box.lo).norm() * params.fov_margin, distance);

  geometry::Cloud wuc_cloud;  // cumulative cloud at the coarse WUC leaf
  std::vector<double> history;
  int last_check = 0;  // history index of the last final check
  for (int it = 0; it < params.max_iterations; ++it) {
    Rng rng(derive_seed(seed, kPurposeDirection, static_cast<std::uint64_t>(it)));
    ScanIteration step;
    step.random = params.random_every > 0 ? it % params.random_every == 0 : it == 0;
    if (step.random) {
      step.direction = random_unit(rng);
    } else {
      // Widest Unexplored Cone with its vertex at the centroid of the cumulative cloud (§3.6).
      const exploration::Cone cone = exploration::widest_unexplored_cone(wuc_cloud, centroid(wuc_cloud));
      step.direction = cone.axis;
    }
    const auto view_from = [&](const Eigen::Vector3d& direction) {
      ScannerView view;
      view.position = centre + direction * distance;
      view.target = centre;
      view.half_fov = half_fov;
      view.rays_per_side = params.rays_per_side;
      if (params.jitter) {
        Rng jitter_rng(derive_seed(seed, kPurposeJitter, static_cast<std::uint64_t>(it)));
        std::uniform_real_distribution<double> u(-0.5, 0.5);
        view.jitter = {u(jitter_rng), u(jitter_rng)};
      }
      return view;
    };
    ScannerView view = view_from(step.direction);
    if (step.random && params.escape_candidates > 1) {
      // Best of several random escape directions by the coverage their scan would add.
      // Candidates are judged on a half-resolution preview scan (4x fewer rays, same ranking).
      const auto preview_gain = [&](ScannerView v) {
        v.rays_per_side = std::max(8, params.rays_per_side / 2);
        return tracker.gain(range_scan(caster, v));
      };
      double best_gain = preview_gain(view);
      const auto consider = [&](const Eigen::Vector3d& d, const ScannerView& candidate) {
        const double g = preview_gain(candidate);
        if (g > best_gain) {
          best_gain = g;
          step.direction = d;
          view = candidate;
        }
      };
      for (int c = 1; c < params.escape_candidates; ++c) {
        // Odd candidates are aimed: a scanner position on the sphere with a clear line of sight to a
        // random uncovered sample (found by rays from the sample), looking at that sample with a field
        // of view narrowed to a patch of aimed_patch_radius (dense rays into necks and cavities);
        // even candidates are plain random directions looking at the centre.
        // With the reachable samples known, the sample is a reachable uncovered one and a viewpoint
        // that sees it is known; otherwise up to 4 uncovered samples are tried (many may be hidden
        // for good: inner shells).
        std::optional<Eigen::Vector3d> sample, aimed;
        for (int attempt = 0; c % 2 == 1 && attempt < 4 && !aimed; ++attempt) {
          const std::optional<std::size_t> index = tracker.random_uncovered(rng);
          if (!index) break;
          sample = tracker.sample(*index);
          aimed = reach != nullptr ? std::optional<Eigen::Vector3d>(
                                         reach->sight_direction(caster, *index, params.aim_tries, rng))
                                   : sight_line_direction(caster, *sample, centre, distance, rng);
        }
        if (aimed) {
          ScannerView candidate = view_from(*aimed);
          if (params.aimed_patch_radius > 0.0) {
            candidate.target = *sample;
            // The later half of the aimed candidates look at a smaller patch (denser rays).
            const double patch = 2 * c > params.escape_candidates && params.aimed_fine_patch_radius > 0.0
                                     ? params.aimed_fine_patch_radius
                                     : params.aimed_patch_radius;
            candidate.half_fov =
                std::min(half_fov, covering_half_fov(patch, (candidate.position - *sample).norm()));
          }
          consider(*aimed, candidate);
        } else {
          const Eigen::Vector3d d = random_unit(rng);
          consider(d, view_from(d));
        }
      }
    }
    const geometry::Cloud hits = range_scan(caster, view);
    step.hits = static_cast<int>(hits.size());
    step.coverage = tracker.add(hits);
    out.points.insert(out.points.end(), hits.begin(), hits.end());
    out.viewpoints.insert(out.viewpoints.end(), hits.size(), view.position);
    if (!hits.empty()) {
      wuc_cloud.insert(wuc_cloud.end(), hits.begin(), hits.end());
      wuc_cloud = geometry::voxel_grid_filter(wuc_cloud, params.wuc_leaf);
    }
    out.iterations.push_back(step);
    history.push_back(reach != nullptr ? tracker.eligible_share() : step.coverage);
    // Stop when the last `patience` scans (since the last final check) together added less than
    // min_gain of the surface, or when all of it is covered; with a final check, only when that
    // confirms the target.
    const int n = static_cast<int>(history.size());
    const bool low_gain = n >= params.min_iterations && n - last_check > params.patience &&
                          history[static_cast<std::size_t>(n - 1)] -
                                  history[static_cast<std::size_t>(n - 1 - params.patience)] <
                              params.min_gain;
    const bool all_covered = history.back() >= 1.0 && n >= params.min_iterations;
    const bool has_check = check != nullptr && check->covered;
    // The tracker has just reached the target: see whether the final test agrees, and if not, aim
    // at what it misses from now on.
    const bool reached = has_check && n >= 2 && history.back() >= check->target &&
                         history[static_cast<std::size_t>(n - 2)] < check->target;
    if (!low_gain && !all_covered && !reached) continue;
    if (!has_check) break;
    tracker.set_covered(check->covered(out));
    const double confirmed = reach != nullptr ? tracker.eligible_share() : tracker.share();
    if (confirmed >= check->target && !reached) break;
    history.back() = confirmed;  // the gains from here on count from the confirmed figure
    last_check = n - 1;
  }
  return out;
}

}  // namespace haptoscope::database
