// Cumulative 3-D edges (thesis §8.3): merging by distance, connected end points dropped, explored
// flags, stable ids.

#include <gtest/gtest.h>

#include "core/mapping/cumulative_edges.hpp"

namespace haptoscope::mapping {
namespace {

using Eigen::Vector3d;

// A straight Tactile-Image edge from a to b, sampled every 2.2 mm (a hi-res sensel pitch), with an end
// point at each end pointing outwards.
sensor::TactileEdge3d segment(const Vector3d& a, const Vector3d& b) {
  sensor::TactileEdge3d e;
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.0022));
  for (int i = 0; i <= n; ++i) e.points.push_back(a + (b - a) * (static_cast<double>(i) / n));
  const Vector3d d = (b - a).normalized();
  e.end_points.push_back(sensor::EdgeEndPoint3d{0, a, -d, true});
  e.end_points.push_back(sensor::EdgeEndPoint3d{n, b, d, true});
  return e;
}

const CumulativeEndPoint* end_near(const CumulativeEdge& e, const Vector3d& p) {
  for (const CumulativeEndPoint& x : e.end_points)
    if ((x.position - p).norm() < 1e-9) return &x;
  return nullptr;
}

TEST(CumulativeEdges, TwoOverlappingObservationsOfOneEdgeBecomeOneEdgeWithTheOuterEnds) {
  CumulativeEdges edges;
  EXPECT_EQ(edges.add({segment(Vector3d(0, 0, 0), Vector3d(0.06, 0, 0))}, 0), std::vector<int>{0});
  // The pad moved 2 cm along the edge: the second view overlaps the first by 4 cm.
  EXPECT_EQ(edges.add({segment(Vector3d(0.02, 0.0005, 0), Vector3d(0.08, 0.0005, 0))}, 1),
            std::vector<int>{0});
  ASSERT_EQ(edges.edges().size(), 1u);
  const CumulativeEdge& e = edges.edges()[0];
  EXPECT_EQ(e.id, 0);
  EXPECT_EQ(e.observations, 2);
  EXPECT_EQ(e.first_step, 0);
  EXPECT_EQ(e.last_step, 1);
  // The inner ends (x = 6 cm of the first view, x = 2 cm of the second) lie on the other view: dropped.
  ASSERT_EQ(e.end_points.size(), 2u);
  const CumulativeEndPoint* start = end_near(e, Vector3d(0, 0, 0));
  const CumulativeEndPoint* finish = end_near(e, Vector3d(0.08, 0.0005, 0));
  ASSERT_NE(start, nullptr);
  ASSERT_NE(finish, nullptr);
  EXPECT_LT((start->direction - Vector3d(-1, 0, 0)).norm(), 1e-9);
  EXPECT_LT((finish->direction - Vector3d(1, 0, 0)).norm(), 1e-9);
  EXPECT_EQ(finish->step, 1);
  // Points: the union, voxel-filtered (leaf 2 mm over 8 cm: about 40 points, not the 65 inputs).
  EXPECT_GE(e.points.size(), 35u);
  EXPECT_LE(e.points.size(), 50u);
}

TEST(CumulativeEdges, EndPointConnectedToAnotherEdgeIsDropped) {
  CumulativeEdges edges;
  edges.add({segment(Vector3d(0, 0, 0), Vector3d(0.05, 0, 0))}, 0);
  // A second edge across the end of the first (a T junction): the first's +x end connects to it.
  edges.add({segment(Vector3d(0.052, -0.03, 0), Vector3d(0.052, 0.03, 0))}, 1);
  ASSERT_EQ(edges.edges().size(), 1u);
  const CumulativeEdge& e = edges.edges()[0];
  EXPECT_EQ(e.end_points.size(), 3u);
  EXPECT_EQ(end_near(e, Vector3d(0.05, 0, 0)), nullptr) << "the connecting end point must be removed";
  EXPECT_NE(end_near(e, Vector3d(0, 0, 0)), nullptr);
  EXPECT_NE(end_near(e, Vector3d(0.052, -0.03, 0)), nullptr);
  EXPECT_NE(end_near(e, Vector3d(0.052, 0.03, 0)), nullptr);
}

TEST(CumulativeEdges, FarEdgesStayApartAndABridgeMergesThemIntoTheOldestId) {
  CumulativeEdges edges;
  edges.add({segment(Vector3d(0, 0, 0), Vector3d(0.03, 0, 0))}, 0);
  edges.add({segment(Vector3d(0, 0.05, 0), Vector3d(0.03, 0.05, 0))}, 1);
  ASSERT_EQ(edges.edges().size(), 2u);
  EXPECT_EQ(edges.edges()[0].id, 0);
  EXPECT_EQ(edges.edges()[1].id, 1);
  EXPECT_GT(cloud_distance(edges.edges()[0].points, edges.edges()[1].points), 0.04);
  // A vertical edge joining the two x = 3 cm ends.
  EXPECT_EQ(edges.add({segment(Vector3d(0.032, 0.001, 0), Vector3d(0.032, 0.049, 0))}, 2),
            std::vector<int>{0});
  ASSERT_EQ(edges.edges().size(), 1u);
  EXPECT_EQ(edges.edges()[0].id, 0);
  EXPECT_EQ(edges.resolve(1), 0);
  EXPECT_EQ(edges.resolve(0), 0);
  EXPECT_EQ(edges.resolve(7), -1);
  EXPECT_EQ(edges.find(1), nullptr);
  // Left: the two x = 0 ends; the bridge's ends and the x = 3 cm ends are all connections.
  const CumulativeEdge& e = edges.edges()[0];
  EXPECT_EQ(e.end_points.size(), 2u);
  EXPECT_NE(end_near(e, Vector3d(0, 0, 0)), nullptr);
  EXPECT_NE(end_near(e, Vector3d(0, 0.05, 0)), nullptr);
  // A new, separate edge gets a fresh id (1 was retired by the merge).
  edges.add({segment(Vector3d(0.2, 0, 0), Vector3d(0.23, 0, 0))}, 3);
  ASSERT_EQ(edges.edges().size(), 2u);
  EXPECT_EQ(edges.edges()[1].id, 2);
}

TEST(CumulativeEdges, TheSameViewAgainKeepsEachEndOnceAndItsExploredFlag) {
  CumulativeEdges edges;
  edges.add({segment(Vector3d(0, 0, 0), Vector3d(0.05, 0, 0))}, 0);
  ASSERT_EQ(edges.edges()[0].end_points.size(), 2u);
  EXPECT_TRUE(edges.mark_explored(0, 1));
  EXPECT_FALSE(edges.mark_explored(0, 2));
  EXPECT_FALSE(edges.mark_explored(5, 0));
  EXPECT_TRUE(edges.edges()[0].has_unexplored_end());
  edges.add({segment(Vector3d(0, 0.0003, 0), Vector3d(0.05, 0.0003, 0))}, 1);
  ASSERT_EQ(edges.edges().size(), 1u);
  const CumulativeEdge& e = edges.edges()[0];
  ASSERT_EQ(e.end_points.size(), 2u);
  const CumulativeEndPoint* explored = end_near(e, Vector3d(0.05, 0, 0));
  ASSERT_NE(explored, nullptr);
  EXPECT_TRUE(explored->explored);
  EXPECT_FALSE(end_near(e, Vector3d(0, 0, 0))->explored);
  edges.mark_explored(0, 0);
  edges.mark_explored(0, 1);
  EXPECT_FALSE(edges.edges()[0].has_unexplored_end());
}

TEST(CumulativeEdges, EdgesWithoutPointsAreIgnored) {
  CumulativeEdges edges;
  EXPECT_TRUE(edges.add({sensor::TactileEdge3d{}}, 0).empty());
  EXPECT_TRUE(edges.edges().empty());
}

}  // namespace
}  // namespace haptoscope::mapping
