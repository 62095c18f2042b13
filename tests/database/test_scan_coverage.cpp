// Autonomous scanning and the coverage metric (thesis §4.2): full scans of a sphere and a cube cover
// >= 98 % of the surface; a deliberately bad scan (one iteration) covers much less, so the metric
// measures something.

#include <gtest/gtest.h>

#include "core/common/rng.hpp"
#include "core/database/autonomous_scan.hpp"
#include "core/database/coverage.hpp"
#include "core/database/object_model.hpp"
#include "core/database/range_scanner.hpp"
#include "core/database/reachability.hpp"
#include "core/database/scan_merge.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::database {
namespace {

DatabaseParams fast_params() {
  DatabaseParams p;
  p.coverage_samples = 20000;
  return p;
}

TEST(RangeScanner, HitsTheFacingSideOfABoxAtTheRightDepth) {
  const sim::Mesh box = sim::make_box({0.1, 0.1, 0.1});
  const sim::RayCaster caster(box);
  ScannerView view;
  view.position = {0.0, 0.0, 0.4};
  view.target = Eigen::Vector3d::Zero();
  view.half_fov = covering_half_fov(0.0866, 0.4);
  view.rays_per_side = 32;
  const geometry::Cloud hits = range_scan(caster, view);
  ASSERT_GT(hits.size(), 300u);
  ASSERT_LT(hits.size(), 32u * 32u);                          // the corners of the image miss the box
  for (const auto& h : hits) EXPECT_NEAR(h.z(), 0.05, 1e-9);  // only the top face is visible
}

TEST(Coverage, TrackerAgreesWithTheKdTreeFigure) {
  const sim::Mesh sphere = sim::make_icosphere(0.04, 3);
  const geometry::Cloud samples = coverage_samples(sphere, 5000, 7);
  // Points on one hemisphere cover about half the surface.
  geometry::Cloud half;
  for (const auto& s : coverage_samples(sphere, 40000, 8))
    if (s.z() > 0.0) half.push_back(s);
  CoverageTracker tracker(samples, 0.002);
  const double tracked = tracker.add(half);
  const double exact = coverage_share(samples, geometry::KdTree(half), 0.002);
  EXPECT_NEAR(tracked, exact, 1e-12);
  EXPECT_NEAR(exact, 0.5, 0.05);
}

class FullScanCoverage : public ::testing::TestWithParam<int> {};

sim::Mesh case_mesh(int which) {
  return which == 0 ? sim::make_icosphere(0.05, 4) : sim::make_box({0.08, 0.08, 0.08});
}

TEST_P(FullScanCoverage, ReachesTheTargetAndOneScanDoesNot) {
  const sim::Mesh mesh = case_mesh(GetParam());
  DatabaseParams p = fast_params();
  const ObjectModel full = build_object_model(mesh, p, 42);
  EXPECT_GE(full.coverage, 0.98) << (GetParam() == 0 ? "sphere" : "cube") << " after " << full.scan_iterations
                                 << " scans";
  EXPECT_LE(full.scan_iterations, p.scan.max_iterations);
  EXPECT_EQ(full.features.size(), full.coarse_points.size());
  EXPECT_EQ(full.fine_normals.size(), full.fine_points.size());

  p.scan.max_iterations = 1;
  p.scan.min_iterations = 1;
  const ObjectModel bad = build_object_model(mesh, p, 42);
  EXPECT_EQ(bad.scan_iterations, 1);
  EXPECT_LT(bad.coverage, 0.6);  // one view sees at most half of a convex object
  EXPECT_GT(bad.coverage, 0.2);
}

INSTANTIATE_TEST_SUITE_P(SphereAndCube, FullScanCoverage, ::testing::Values(0, 1));

// An 8 cm box with a closed 4 cm box inside it (an inner shell no outside view can reach).
sim::Mesh nested_boxes() {
  sim::Mesh outer = sim::make_box({0.08, 0.08, 0.08});
  const sim::Mesh inner = sim::make_box({0.04, 0.04, 0.04});
  const auto offset = static_cast<int>(outer.vertices.size());
  outer.vertices.insert(outer.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (const auto& t : inner.triangles)
    outer.triangles.emplace_back(t[0] + offset, t[1] + offset, t[2] + offset);
  return outer;
}

double reachable_share(const sim::Mesh& mesh, const DatabaseParams& p) {
  const sim::RayCaster caster(mesh);
  const Reachability reach(caster, coverage_surface_samples(mesh, p.coverage_samples, 11),
                           scan_sphere(mesh, p.scan), p.reach_viewpoints, p.reach_coarse_viewpoints,
                           p.reach_local_viewpoints, p.reach_tolerance, p.reach_grow_radius);
  return reach.share();
}

TEST(Reachability, ViewpointDirectionsAreUnitAndSpread) {
  const auto d = viewpoint_directions(256);
  ASSERT_EQ(d.size(), 256u);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& u : d) {
    EXPECT_NEAR(u.norm(), 1.0, 1e-12);
    sum += u;
  }
  EXPECT_LT(sum.norm() / 256.0, 0.05);  // area-uniform: no preferred side
}

TEST(Reachability, AClosedCubeIsReachableEverywhere) {
  EXPECT_GE(reachable_share(sim::make_box({0.08, 0.08, 0.08}), fast_params()), 0.995);
}

TEST(Reachability, AnInnerShellIsNotReachable) {
  // Analytic: the outer box's share of the total area, 6 * 8^2 / (6 * 8^2 + 6 * 4^2) = 0.8.
  EXPECT_NEAR(reachable_share(nested_boxes(), fast_params()), 0.8, 0.01);
}

TEST(Reachability, FullScanOfNestedBoxesCoversTheReachableSurface) {
  const ObjectModel m = build_object_model(nested_boxes(), fast_params(), 42);
  EXPECT_NEAR(m.coverage, 0.8, 0.02);  // the raw figure is capped by the hidden inner box
  EXPECT_NEAR(m.reachable, 0.8, 0.01);
  EXPECT_GE(m.coverage_of_reachable, 0.98) << "after " << m.scan_iterations << " scans";
}

TEST(Reachability, TrackerAimsOnlyAtEligibleSamples) {
  const geometry::Cloud samples = {{0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}, {0.2, 0.0, 0.0}};
  CoverageTracker tracker(samples, 0.002);
  tracker.set_eligible({0, 1, 0});
  Rng rng(5);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(tracker.random_uncovered(rng), std::optional<std::size_t>(1));
  EXPECT_NEAR(tracker.gain({{0.1, 0.0, 0.0}, {0.2, 0.0, 0.0}}), 1.0, 1e-12);  // counts eligible only
  tracker.add({{0.1, 0.0, 0.0}});
  EXPECT_FALSE(tracker.random_uncovered(rng).has_value());
  EXPECT_NEAR(tracker.eligible_share(), 1.0, 1e-12);
  EXPECT_NEAR(tracker.share(), 1.0 / 3.0, 1e-12);
}

TEST(ScanMerge, NormalsPointTowardsTheScanner) {
  const sim::Mesh sphere = sim::make_icosphere(0.05, 4);
  const ObjectModel m = build_object_model(sphere, fast_params(), 3);
  ASSERT_FALSE(m.fine_points.empty());
  int outward = 0;
  for (std::size_t i = 0; i < m.fine_points.size(); ++i)
    outward += m.fine_normals[i].dot(m.fine_points[i].normalized()) > 0.9 ? 1 : 0;
  EXPECT_GT(outward, static_cast<int>(0.99 * static_cast<double>(m.fine_points.size())));
  // Leaves: the coarse cloud is much sparser than the fine one.
  EXPECT_LT(m.coarse_points.size() * 4, m.fine_points.size());
}

TEST(ScanMerge, VoxelMergeIsDeterministicAndAveragesViews) {
  const geometry::Cloud pts = {{0.0001, 0.0001, 0.0}, {0.0009, 0.0001, 0.0}, {0.0051, 0.0, 0.0}};
  const geometry::Cloud views = {{0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}};
  const MergedCloud m = voxel_merge(pts, views, 0.002);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_NEAR(m.points[0].x(), 0.0005, 1e-12);
  EXPECT_GT(m.view_dirs[0].z(), 0.99);
  EXPECT_GT(m.view_dirs[1].y(), 0.99);
}

}  // namespace
}  // namespace haptoscope::database
