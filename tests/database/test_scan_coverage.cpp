// Autonomous scanning and the coverage metric (thesis §4.2): full scans of a sphere and a cube cover
// >= 98 % of the surface; a deliberately bad scan (one iteration) covers much less, so the metric
// measures something.

#include <gtest/gtest.h>

#include "core/common/rng.hpp"
#include "core/database/autonomous_scan.hpp"
#include "core/database/coverage.hpp"
#include "core/database/object_model.hpp"
#include "core/database/range_scanner.hpp"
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
