// Where the scan of an object leaves reachable surface uncovered (a diagnostic for the coverage
// target of docs/database.md): repeats an object's reachability and autonomous scan exactly as the
// database build does (same samples, same seed), then groups the uncovered reachable samples into
// surface patches (4 mm connectivity) and prints the largest with their position, normal and the
// best viewing angle a scanner on the sphere has on them. Optionally writes a PLY per object with
// the samples coloured: covered grey, uncovered reachable red, unreachable blue.
//
//   bench_coverage_gaps [--manifest FILE] [--ply DIR] NAME...
//   bench_coverage_gaps [--manifest FILE] --build OUT.hdb   (build the whole manifest, 2 jobs, and
//                                                            print the coverage figures per object)

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/assets/manifest.hpp"
#include "core/common/rng.hpp"
#include "core/database/autonomous_scan.hpp"
#include "core/database/coverage.hpp"
#include "core/database/database_build.hpp"
#include "core/database/reachability.hpp"
#include "core/database/scan_merge.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/sim/ray_caster.hpp"

namespace {

using namespace haptoscope;

constexpr std::uint64_t kPurposeObject = 0x4f424a4543543031ull;    // "OBJECT01" (database_build.cpp)
constexpr std::uint64_t kPurposeCoverage = 0x434f564552414745ull;  // "COVERAGE" (object_model.cpp)

void write_ply(const std::string& path, const std::vector<sim::SurfaceSample>& samples,
               const std::vector<std::uint8_t>& reachable, const std::vector<std::uint8_t>& covered) {
  std::ofstream f(path);
  f << "ply\nformat ascii 1.0\nelement vertex " << samples.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar "
       "green\nproperty uchar blue\nend_header\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& p = samples[i].point;
    const char* c = covered[i] != 0 ? "160 160 160" : reachable[i] != 0 ? "255 0 0" : "0 0 255";
    f << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << c << '\n';
  }
}

int diagnose(const database::BuildInput& in, const database::DatabaseParams& params,
             const std::string& ply_dir) {
  sim::MeshLoadOptions options;
  if (!sim::parse_units(in.units, options.units)) return 1;
  options.fit_max_length = in.fit_max_length;
  auto loaded = sim::load_mesh(in.mesh_path, options);
  auto hash = database::input_hash(in, params);
  if (!loaded || !hash) {
    std::fprintf(stderr, "%s: cannot load\n", in.name.c_str());
    return 1;
  }
  const sim::Mesh& mesh = loaded->mesh;
  const std::uint64_t seed =
      derive_seed(params.seed, kPurposeObject, std::stoull(hash->substr(0, 16), nullptr, 16));
  const auto surface = database::coverage_surface_samples(mesh, params.coverage_samples,
                                                          derive_seed(seed, kPurposeCoverage, 0));
  geometry::Cloud samples;
  for (const auto& s : surface) samples.push_back(s.point);
  const sim::RayCaster caster(mesh);
  const database::ScanSphere sphere = database::scan_sphere(mesh, params.scan);
  const database::Reachability reach(caster, surface, sphere, params.reach_viewpoints,
                                     params.reach_coarse_viewpoints, params.reach_local_viewpoints,
                                     params.reach_tolerance, params.reach_grow_radius);
  std::printf("%s: reachability %.1f M occlusion rays\n", in.name.c_str(),
              1e-6 * static_cast<double>(reach.rays()));
  database::CoverageTracker tracker(samples, params.coverage_distance);
  tracker.set_eligible(reach.mask());
  const database::FinalCoverageCheck check = database::merged_coverage_check(
      samples, params.fine_leaf, params.coverage_distance, params.coverage_target);
  const database::AutonomousScan scan =
      database::scan_autonomously(caster, params.scan, tracker, seed, &reach, &check);
  const database::MergedCloud fine = database::voxel_merge(scan.points, scan.viewpoints, params.fine_leaf);
  const geometry::KdTree fine_tree(fine.points);
  const std::vector<std::uint8_t> covered =
      database::covered_samples(samples, fine_tree, params.coverage_distance);
  {
    // Experiment: raw hits, and a merge that splits voxels by the side of the surface (oriented normal).
    const auto of_reach = [&](const geometry::Cloud& cloud) {
      const geometry::KdTree t(cloud);
      const auto c = database::covered_samples(samples, t, params.coverage_distance);
      std::size_t r = 0, b = 0;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        r += reach.reachable(i) ? 1 : 0;
        b += reach.reachable(i) && c[i] != 0 ? 1 : 0;
      }
      return 100.0 * static_cast<double>(b) / static_cast<double>(std::max<std::size_t>(r, 1));
    };
    std::vector<Eigen::Vector3d> nrm(scan.points.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const Eigen::Vector3d d = (scan.points[i] - scan.viewpoints[i]).normalized();
      if (auto h = caster.cast(scan.viewpoints[i], d))
        nrm[i] = h->normal.dot(d) > 0 ? Eigen::Vector3d(-h->normal) : h->normal;
    }
    std::map<std::array<long long, 3>, std::vector<std::pair<Eigen::Vector3d, std::vector<std::size_t>>>> vox;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& p = scan.points[i];
      auto& cl = vox[{(long long)std::floor(p.x() / params.fine_leaf),
                      (long long)std::floor(p.y() / params.fine_leaf),
                      (long long)std::floor(p.z() / params.fine_leaf)}];
      bool placed = false;
      for (auto& c : cl)
        if (c.first.dot(nrm[i]) > -0.5) {
          c.second.push_back(i);
          placed = true;
          break;
        }
      if (!placed) cl.push_back({nrm[i], {i}});
    }
    geometry::Cloud split;
    for (const auto& [k, cl] : vox)
      for (const auto& c : cl) {
        Eigen::Vector3d s = Eigen::Vector3d::Zero();
        for (std::size_t i : c.second) s += scan.points[i];
        split.push_back(s / static_cast<double>(c.second.size()));
      }
    std::printf(
        "  of reachable: raw hits %.2f %%, voxel centroids %.2f %% (%zu), split by side %.2f %% (%zu)\n",
        of_reach(scan.points), of_reach(fine.points), fine.points.size(), of_reach(split), split.size());
  }
  std::size_t n_reach = 0, n_both = 0, n_cov = 0, aimed = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    n_reach += reach.reachable(i) ? 1 : 0;
    n_both += reach.reachable(i) && covered[i] != 0 ? 1 : 0;
    n_cov += covered[i];
  }
  for (const auto& it : scan.iterations) aimed += it.random ? 1 : 0;
  const double cor = static_cast<double>(n_both) / static_cast<double>(std::max<std::size_t>(n_reach, 1));
  std::printf(
      "%s: %zu triangles, %d scans (%zu escapes), coverage %.1f %%, reachable %.1f %%, of reachable %.2f %%, "
      "tracker %.2f %%\n",
      in.name.c_str(), mesh.triangles.size(), static_cast<int>(scan.iterations.size()), aimed,
      100.0 * static_cast<double>(n_cov) / static_cast<double>(samples.size()), 100.0 * reach.share(),
      100.0 * cor, 100.0 * tracker.eligible_share());
  std::printf("  eligible share by scan:");
  for (std::size_t k = 0; k < scan.iterations.size(); k += 4)
    std::printf(" %zu:%.2f", k, 100.0 * scan.iterations[k].coverage);
  std::printf("\n");
  // Uncovered reachable samples grouped by 4 mm connectivity.
  std::vector<std::size_t> gap;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (reach.reachable(i) && covered[i] == 0) gap.push_back(i);
  geometry::Cloud gap_points;
  for (std::size_t i : gap) gap_points.push_back(samples[i]);
  const geometry::KdTree gap_tree(gap_points);
  std::vector<int> label(gap.size(), -1);
  std::vector<std::vector<std::size_t>> patches;
  for (std::size_t s = 0; s < gap.size(); ++s) {
    if (label[s] >= 0) continue;
    patches.emplace_back();
    std::vector<std::size_t> stack{s};
    label[s] = static_cast<int>(patches.size() - 1);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      patches.back().push_back(k);
      for (const auto& n : gap_tree.within_radius(gap_points[k], 0.004)) {
        const auto j = static_cast<std::size_t>(n.index);
        if (label[j] < 0) {
          label[j] = label[s];
          stack.push_back(j);
        }
      }
    }
  }
  std::sort(patches.begin(), patches.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::printf("  %zu uncovered reachable samples (%.2f %% of reachable) in %zu patches; largest:\n",
              gap.size(), 100.0 * static_cast<double>(gap.size()) / static_cast<double>(n_reach),
              patches.size());
  const std::vector<Eigen::Vector3d> dirs = database::viewpoint_directions(params.reach_viewpoints);
  for (std::size_t p = 0; p < std::min<std::size_t>(patches.size(), 8); ++p) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    double nearest_fine = 0.0;
    for (std::size_t k : patches[p]) {
      c += samples[gap[k]];
      n += surface[gap[k]].normal;
      nearest_fine += fine_tree.nearest(samples[gap[k]]).distance;
    }
    c /= static_cast<double>(patches[p].size());
    nearest_fine /= static_cast<double>(patches[p].size());
    // Best facing angle and number of clear viewpoints for the patch's first sample.
    const std::size_t i0 = gap[patches[p].front()];
    int clear = 0;
    double best_cos = 0.0;
    for (const auto& u : dirs) {
      const Eigen::Vector3d to = sphere.centre + u * sphere.distance - samples[i0];
      const double t = to.norm();
      if (caster.occluded(samples[i0], to / t, t, params.reach_tolerance)) continue;
      ++clear;
      best_cos = std::max(best_cos, std::abs(surface[i0].normal.dot(to / t)));
    }
    std::printf(
        "    %5zu samples (%.2f %%) at (%.1f, %.1f, %.1f) cm, mean normal (%.2f %.2f %.2f) |%.2f|, "
        "nearest scan point %.1f mm; first sample: %d of %zu viewpoints clear, best view %.0f deg "
        "off the normal\n",
        patches[p].size(), 100.0 * static_cast<double>(patches[p].size()) / static_cast<double>(n_reach),
        100 * c.x(), 100 * c.y(), 100 * c.z(), n.normalized().x(), n.normalized().y(), n.normalized().z(),
        n.norm() / static_cast<double>(patches[p].size()), 1000.0 * nearest_fine, clear, dirs.size(),
        std::acos(std::min(1.0, best_cos)) * 180.0 / 3.14159265358979);
  }
  {
    // How deep under the visible surface are the uncovered reachable samples? Strict visibility:
    // a clear line beyond 0.05 mm to one of the viewpoints (or along +-normal), and else the
    // distance from the sample to the first surface along its clearest line.
    std::size_t strict = 0;
    std::vector<int> depth_hist(6, 0);  // 0-0.5, 0.5-1, 1-1.5, 1.5-2, >2 mm, none
    for (std::size_t i : gap) {
      bool seen = false;
      double best_depth = 1e9;
      for (const auto& u : dirs) {
        const Eigen::Vector3d to = sphere.centre + u * sphere.distance - samples[i];
        const double t = to.norm();
        const auto h = caster.cast(samples[i], to / t, t, 5e-5);
        if (!h) {
          seen = true;
          break;
        }
        // The line is blocked at h->t; if beyond that the rest is clear, the blocker is the visible surface.
        if (!caster.occluded(samples[i], to / t, t, h->t + params.reach_tolerance * 0 + 1e-4))
          best_depth = std::min(best_depth, h->t);
      }
      if (seen)
        ++strict;
      else
        depth_hist[best_depth < 5e-4     ? 0
                   : best_depth < 1e-3   ? 1
                   : best_depth < 1.5e-3 ? 2
                   : best_depth < 2e-3   ? 3
                   : best_depth < 1      ? 4
                                         : 5]++;
    }
    std::printf(
        "  of %zu uncovered reachable: %zu strictly visible; hidden under a surface at 0-0.5 mm %d, 0.5-1 "
        "%d, 1-1.5 %d, 1.5-2 %d, >2 %d, none %d\n",
        gap.size(), strict, depth_hist[0], depth_hist[1], depth_hist[2], depth_hist[3], depth_hist[4],
        depth_hist[5]);
  }
  if (!ply_dir.empty()) write_ply(ply_dir + "/" + in.name + ".ply", surface, reach.mask(), covered);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string manifest = std::string(HAPTOSCOPE_SOURCE_DIR) + "/assets/manifest.json", ply_dir;
  std::vector<std::string> names;
  std::string build_out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--manifest" && i + 1 < argc)
      manifest = argv[++i];
    else if (a == "--ply" && i + 1 < argc)
      ply_dir = argv[++i];
    else if (a == "--build" && i + 1 < argc)
      build_out = argv[++i];
    else
      names.push_back(a);
  }
  auto inputs = database::inputs_from_manifest(manifest);
  if (!inputs) {
    std::fprintf(stderr, "%s\n", inputs.error().message.c_str());
    return 1;
  }
  database::DatabaseParams params;
  if (const char* m = std::getenv("MAXIT")) params.scan.max_iterations = std::atoi(m);
  if (!build_out.empty()) {
    database::BuildOptions options;
    options.jobs = 2;
    auto summary = database::build_database(*inputs, params, build_out, options);
    if (!summary) {
      std::fprintf(stderr, "%s\n", summary.error().message.c_str());
      return 1;
    }
    int below = 0;
    std::printf("%-20s %9s %9s %9s %6s %8s\n", "object", "of reach.", "raw", "reachable", "scans", "time s");
    for (const auto& o : summary->objects) {
      below += o.coverage_of_reachable < params.coverage_target ? 1 : 0;
      std::printf("%-20s %8.1f%% %8.1f%% %8.1f%% %6d %8.2f%s\n", o.name.c_str(),
                  100 * o.coverage_of_reachable, 100 * o.coverage, 100 * o.reachable, o.scan_iterations,
                  o.seconds, o.coverage_of_reachable < params.coverage_target ? "  below" : "");
    }
    const auto& t = summary->times;
    std::printf(
        "%zu objects in %.1f s, %d below the target; stages (s, summed): reachability %.1f scan %.1f merge "
        "%.1f "
        "normals %.1f features %.1f distance field %.1f\n",
        summary->objects.size(), summary->seconds, below, t.reach, t.scan, t.merge, t.normals, t.features,
        t.distance_field);
    return 0;
  }
  int rc = 0;
  for (const auto& in : *inputs)
    if (names.empty() || std::find(names.begin(), names.end(), in.name) != names.end())
      rc |= diagnose(in, params, ply_dir);
  return rc;
}
