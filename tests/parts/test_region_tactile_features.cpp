// Tactile-Image features (thesis §9.1) in recognition by parts: the regions carry the features of the
// PC_cum points they segment, and a region filter with tactile_image_features takes them (all-zero
// features leave no triplet member) instead of the FPFH of the region cloud.

#include <gtest/gtest.h>

#include "core/parts/region_filter.hpp"
#include "core/parts/regions.hpp"
#include "tests/features/fpfh_test_util.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

using features::testing::constant_fpfh;

TEST(RegionTactileFeatures, RegionsCarryTheFeaturesOfTheirPoints) {
  const testing::StraightEdgeScene scene = testing::straight_edge_scene();
  std::vector<features::Fpfh> feats;
  for (int i = 0; i < 60; ++i) feats.push_back(constant_fpfh(static_cast<float>(i)));
  RegionTracker tracker(scene.params);
  const std::vector<Region> regions = tracker.update(scene.edges, scene.cloud, &feats);
  ASSERT_EQ(regions.size(), 1u);
  const Region& r = regions[0];
  ASSERT_EQ(r.features.size(), r.points.size());
  EXPECT_GE(r.points.size(), 14u);  // at least i = 0, 3, ..., 39 (within region_distance of the edge)
  EXPECT_LE(r.points.size(), 20u);
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const int i = static_cast<int>(std::lround(r.points[k].x() / 0.001));
    EXPECT_EQ(i % 3, 0);
    EXPECT_FLOAT_EQ(r.features[k][0], static_cast<float>(i));
  }
  RegionTracker plain(scene.params);
  EXPECT_TRUE(plain.update(scene.edges, scene.cloud).front().features.empty());  // no features given
}

TEST(RegionTactileFeatures, RegionFilterTakesTheRegionFeaturesWhenSwitchedOn) {
  static const database::Database objects = testing::named_objects({"a"});
  database::PartRecord rec;
  rec.object_name = "a";
  rec.part_index = 0;
  rec.T_object_part = geometry::Pose::Identity();
  rec.dense_points = testing::plane_patch(0.04, 0.02, 0.004);
  rec.sparse_points = testing::plane_patch(0.04, 0.02, 0.01);
  rec.edge_points = {Eigen::Vector3d(-0.02, 0, 0), Eigen::Vector3d(0.02, 0, 0)};
  rec.features.assign(rec.sparse_points.size(), constant_fpfh(1.0f));
  auto db = make_part_database(objects, {rec});
  ASSERT_TRUE(db) << db.error().message;
  geometry::Cloud region;
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.1, 0.0, 0.05, 0.2, 0.0, 0.5);
  for (const auto& p : rec.dense_points) region.push_back(T * p);  // 4 mm: normals and FPFH of its own
  const std::vector<features::Fpfh> zeros(region.size(), constant_fpfh(0.0f));
  const std::vector<features::Fpfh> ones(region.size(), constant_fpfh(1.0f));
  const auto hypotheses = [&](bool tactile, const std::vector<features::Fpfh>& f) {
    recognition::RecognitionParams p = PartsParams{}.filter;
    p.tactile_image_features = tactile;
    p.triplet_min_dist = 0.005;
    PartSearchParams search;
    search.feature_pruning = true;  // features enter the search only through Batch RANSAC's pruning
    RegionFilter filter(*db, p, 5, search);
    filter.start({0, &region, nullptr, &f});
    return filter.state().size();
  };
  EXPECT_EQ(hypotheses(true, zeros), 0u);
  EXPECT_GT(hypotheses(true, ones), 0u);
  EXPECT_GT(hypotheses(false, zeros), 0u);  // ignored: the region cloud's own FPFH
}

}  // namespace
}  // namespace haptoscope::parts
