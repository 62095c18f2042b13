// The pads' normals in recognition by parts: the regions carry the normals (mapping::StepMaps::
// cumulative_normals) of the PC_cum points they segment, as the whole-object methods take them
// (RecognitionParams::tactile_normals) instead of PCA normals flipped away from the region's centroid.

#include <gtest/gtest.h>

#include "core/parts/regions.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

TEST(RegionNormals, RegionsCarryTheNormalsOfTheirPoints) {
  const testing::StraightEdgeScene scene = testing::straight_edge_scene();
  std::vector<Eigen::Vector3d> normals;
  for (int i = 0; i < 60; ++i)
    normals.push_back(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
  RegionTracker tracker(scene.params);
  const std::vector<Region> regions = tracker.update(scene.edges, scene.cloud, nullptr, &normals);
  ASSERT_EQ(regions.size(), 1u);
  const Region& r = regions.front();
  ASSERT_GE(r.points.size(), 15u);  // the near points (the edge is voxel-filtered at 2 mm)
  ASSERT_EQ(r.normals.size(), r.points.size());
  EXPECT_TRUE(r.features.empty());
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const int i = static_cast<int>(std::lround(r.points[k].x() / 0.001));  // the source point's index
    EXPECT_EQ(r.normals[k], normals[static_cast<std::size_t>(i)]) << k;
  }
  // Normals of another size than the cloud are not used.
  normals.pop_back();
  RegionTracker other(scene.params);
  const std::vector<Region> without = other.update(scene.edges, scene.cloud, nullptr, &normals);
  ASSERT_EQ(without.size(), 1u);
  EXPECT_TRUE(without.front().normals.empty());
}

}  // namespace
}  // namespace haptoscope::parts
