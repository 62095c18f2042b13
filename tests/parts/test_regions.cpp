// Regions (thesis §9.3.1-9.3.2): segmentation from PC_cum and the New / Modified / Unchanged /
// Merged / Deleted transitions over the cumulative edges' stable ids.

#include <gtest/gtest.h>

#include "core/parts/regions.hpp"

namespace haptoscope::parts {
namespace {

// A straight Tactile-Image-like edge from a to b (points every 2 mm, end points at both ends).
sensor::TactileEdge3d line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  sensor::TactileEdge3d e;
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.002));
  for (int i = 0; i <= n; ++i) {
    e.points.push_back(a + (b - a) * (static_cast<double>(i) / n));
    e.sensels.push_back(i);
  }
  e.end_points.push_back({0, a, (a - b).normalized(), false});
  e.end_points.push_back({n, b, (b - a).normalized(), false});
  return e;
}

// PC_cum: a strip of surface points (every 5 mm) along a segment, 1 cm wide, on z = 0.
void add_strip(geometry::Cloud& cloud, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.005));
  for (int i = 0; i <= n; ++i)
    for (double w : {-0.005, 0.0, 0.005})
      cloud.push_back(a + (b - a) * (static_cast<double>(i) / n) + Eigen::Vector3d(0, w, 0));
}

const Region* find(const std::vector<Region>& rs, int id, bool deleted = false) {
  for (const Region& r : rs)
    if (r.id == id && (r.status == RegionStatus::deleted) == deleted) return &r;
  return nullptr;
}

TEST(Regions, SegmentationTakesThePointsNearTheEdge) {
  const geometry::Cloud edge = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0, 0)};
  const geometry::Cloud cloud = {Eigen::Vector3d(0, 0.014, 0), Eigen::Vector3d(0.01, 0, 0.016),
                                 Eigen::Vector3d(0.005, 0.0, 0.0), Eigen::Vector3d(-0.02, 0, 0)};
  const geometry::Cloud r = segment_region(edge, cloud, 0.015);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0], cloud[0]);
  EXPECT_EQ(r[1], cloud[2]);
}

TEST(Regions, StatusTransitionsNewUnchangedModifiedMergedDeleted) {
  mapping::CumulativeEdges edges;
  RegionTracker tracker;
  geometry::Cloud cloud;
  const Eigen::Vector3d a0(0, 0, 0), a1(0.04, 0, 0), a2(0.08, 0, 0);
  const Eigen::Vector3d b0(0.16, 0, 0), b1(0.20, 0, 0);

  // Step 0: one edge -> one New region.
  edges.add({line(a0, a1)}, 0);
  add_strip(cloud, a0, a1);
  std::vector<Region> rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 1u);
  const int a = rs[0].id;
  EXPECT_EQ(rs[0].status, RegionStatus::new_region);
  EXPECT_EQ(rs[0].previous_points, 0);
  const int a_points = static_cast<int>(rs[0].points.size());

  // Step 1: nothing new -> Unchanged.
  rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].status, RegionStatus::unchanged);
  EXPECT_EQ(rs[0].previous_points, a_points);

  // Step 2: a few more points (under 10 %) -> still Unchanged.
  cloud.push_back(Eigen::Vector3d(0.02, 0.01, 0));
  rs = tracker.update(edges, cloud);
  EXPECT_EQ(rs[0].status, RegionStatus::unchanged);

  // Step 3: the edge grows to twice its length -> Modified; a far edge appears -> New.
  edges.add({line(a1, a2)}, 3);
  add_strip(cloud, a1, a2);
  edges.add({line(b0, b1)}, 3);
  add_strip(cloud, b0, b1);
  rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 2u);
  const Region* ra = find(rs, a);
  ASSERT_NE(ra, nullptr);
  EXPECT_EQ(ra->status, RegionStatus::modified);
  const int b = rs[0].id == a ? rs[1].id : rs[0].id;
  EXPECT_GT(b, a);
  EXPECT_EQ(find(rs, b)->status, RegionStatus::new_region);

  // Step 4: a bridge joins them -> the oldest id is Merged (absorbing b), b is Deleted into a.
  edges.add({line(a2, b0)}, 4);
  add_strip(cloud, a2, b0);
  rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 2u);
  const Region* merged = find(rs, a);
  const Region* gone = find(rs, b, true);
  ASSERT_NE(merged, nullptr);
  ASSERT_NE(gone, nullptr);
  EXPECT_EQ(merged->status, RegionStatus::merged);
  EXPECT_EQ(merged->merged_from, std::vector<int>{b});
  EXPECT_EQ(gone->merged_into, a);
  EXPECT_GT(gone->previous_points, 0);
  EXPECT_EQ(rs.back().status, RegionStatus::deleted);  // alive first, then Deleted

  // Step 5: the merged region stays; the deleted id does not come back.
  rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].id, a);
  EXPECT_EQ(rs[0].status, RegionStatus::unchanged);
}

TEST(Regions, TooSmallEdgesAndCloudsAreNoRegion) {
  mapping::CumulativeEdges edges;
  RegionTracker tracker;
  edges.add({line({0, 0, 0}, {0.04, 0, 0})}, 0);
  geometry::Cloud cloud = {Eigen::Vector3d(0.01, 0, 0)};  // 1 point < min_region_points
  EXPECT_TRUE(tracker.update(edges, cloud).empty());
  add_strip(cloud, {0, 0, 0}, {0.04, 0, 0});
  const auto rs = tracker.update(edges, cloud);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].status, RegionStatus::new_region);  // first seen as a region now
}

}  // namespace
}  // namespace haptoscope::parts
