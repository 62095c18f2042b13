#include "core/database/object_model.hpp"

#include <chrono>

#include "core/common/rng.hpp"
#include "core/database/autonomous_scan.hpp"
#include "core/database/coverage.hpp"
#include "core/database/scan_merge.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::database {
namespace {

constexpr std::uint64_t kPurposeCoverage = 0x434f564552414745ull;  // "COVERAGE"

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  load += o.load;
  reach += o.reach;
  scan += o.scan;
  merge += o.merge;
  normals += o.normals;
  features += o.features;
  distance_field += o.distance_field;
  write += o.write;
  return *this;
}

ObjectModel build_object_model(const sim::Mesh& mesh, const DatabaseParams& params, std::uint64_t seed,
                               const StageCallback& on_stage) {
  const auto stage = [&](const char* name) {
    if (on_stage) on_stage(name);
  };
  ObjectModel m;
  m.extent = sim::bounding_box_extent(mesh);
  m.surface_area = sim::surface_area(mesh);
  m.triangles = mesh.triangles.size();
  Stopwatch clock;

  // The reachable surface first: it decides where the aimed escape views look (docs/database.md).
  stage("reachability");
  const std::vector<sim::SurfaceSample> surface =
      coverage_surface_samples(mesh, params.coverage_samples, derive_seed(seed, kPurposeCoverage, 0));
  geometry::Cloud samples;
  samples.reserve(surface.size());
  for (const auto& s : surface) samples.push_back(s.point);
  AutonomousScan scan;
  std::vector<std::uint8_t> reachable;
  {
    const sim::RayCaster caster(mesh);
    const Reachability reach(caster, surface, scan_sphere(mesh, params.scan), params.reach_viewpoints,
                             params.reach_coarse_viewpoints, params.reach_local_viewpoints,
                             params.reach_tolerance, params.reach_grow_radius);
    reachable = reach.mask();
    m.reachable = reach.share();
    m.times.reach = clock.lap();
    stage("scan");
    CoverageTracker tracker(samples, params.coverage_distance);
    tracker.set_eligible(reachable);
    const FinalCoverageCheck check =
        merged_coverage_check(samples, params.fine_leaf, params.coverage_distance, params.coverage_target);
    scan = scan_autonomously(caster, params.scan, tracker, seed, &reach, &check);
  }
  m.scan_iterations = static_cast<int>(scan.iterations.size());
  m.scan_hits = static_cast<int>(scan.points.size());
  m.times.scan = clock.lap();

  stage("merge");
  const MergedCloud fine = voxel_merge(scan.points, scan.viewpoints, params.fine_leaf);
  const MergedCloud coarse = voxel_merge(scan.points, scan.viewpoints, params.coarse_leaf);
  scan = {};
  m.fine_points = fine.points;
  m.coarse_points = coarse.points;
  const geometry::KdTree fine_tree(fine.points);
  {
    const std::vector<std::uint8_t> covered = covered_samples(samples, fine_tree, params.coverage_distance);
    std::size_t n_covered = 0, n_reachable = 0, n_both = 0;
    for (std::size_t i = 0; i < covered.size(); ++i) {
      n_covered += covered[i];
      n_reachable += reachable[i];
      n_both += covered[i] & reachable[i];
    }
    m.coverage = samples.empty() ? 0.0 : static_cast<double>(n_covered) / static_cast<double>(samples.size());
    m.coverage_of_reachable =
        n_reachable == 0 ? 0.0 : static_cast<double>(n_both) / static_cast<double>(n_reachable);
  }
  m.times.merge = clock.lap();

  // Normals by PCA on the fine cloud: at a 2 mm leaf the 7 mm radius holds ~40 neighbours, at 5 mm
  // only ~6, too few for a stable plane fit. Each coarse point takes the normal of its nearest fine
  // point (docs/database.md).
  stage("normals");
  m.fine_normals =
      features::estimate_normals(fine.points, params.features.normal_radius, viewpoints_of(fine));
  m.coarse_normals.reserve(coarse.points.size());
  for (const auto& p : coarse.points) {
    const geometry::Neighbour n = fine_tree.nearest(p);
    m.coarse_normals.push_back(n.index >= 0 ? m.fine_normals[static_cast<std::size_t>(n.index)]
                                            : Eigen::Vector3d::Zero());
  }
  m.times.normals = clock.lap();

  // FPFH on the coarse cloud (support = the coarse cloud): the density the 5 mm pads give to the
  // query clouds, so database and query histograms are comparable (docs/database.md).
  stage("features");
  m.features = features::compute_fpfh(m.coarse_points, m.coarse_normals, params.features.feature_radius, {},
                                      params.features.threads);
  m.times.features = clock.lap();

  stage("distance field");
  m.distance_field = geometry::DistanceField(m.fine_points, params.distance_field);
  m.times.distance_field = clock.lap();
  return m;
}

}  // namespace haptoscope::database
