// Tactile-Image feature fusion (thesis §9.1.2): Eq 9.1 running mean on a constructed case, the
// voxel-leaf vicinity rule and border sensels.

#include <gtest/gtest.h>

#include "core/features/tactile_feature_cloud.hpp"
#include "tests/features/fpfh_test_util.hpp"

namespace haptoscope::features {
namespace {

using testing::constant_fpfh;

TEST(TactileFeatureCloud, Eq91IsTheRunningMeanOfEveryImageThatSawThePoint) {
  TactileFeatureCloud cloud(0.005);
  const Eigen::Vector3d p(0.01, 0.02, 0.03);
  // The same surface point seen by four images with features 2, 4, 9 and (bin-dependent) 1 + b.
  const std::vector<float> seen = {2.0f, 4.0f, 9.0f};
  for (std::size_t k = 0; k < seen.size(); ++k) {
    TactileImageFeatures img{
        {p + Eigen::Vector3d(0.001 * static_cast<double>(k), 0, 0)}, {constant_fpfh(seen[k])}, {true}};
    EXPECT_EQ(cloud.add(img), k == 0 ? 1u : 0u);
  }
  Fpfh ramp;
  for (int b = 0; b < kFpfhSize; ++b) ramp[b] = 1.0f + static_cast<float>(b);
  cloud.add(TactileImageFeatures{{p}, {ramp}, {true}});
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.counters()[0], 4);
  for (int b = 0; b < kFpfhSize; ++b)  // brute-force mean of the four observations
    EXPECT_NEAR(cloud.features()[0][b], (2.0f + 4.0f + 9.0f + ramp[b]) / 4.0f, 1e-5) << "bin " << b;
  EXPECT_EQ(cloud.points()[0], p);  // the point keeps its first position
}

TEST(TactileFeatureCloud, PointsFartherThanTheLeafAreAppendedAndBorderSenselsUpdateNothing) {
  TactileFeatureCloud cloud(0.005);
  cloud.add(TactileImageFeatures{{Eigen::Vector3d::Zero()}, {constant_fpfh(1.0f)}, {true}});
  // 6 mm away: a new point; 4 mm away but a border sensel: ignored.
  EXPECT_EQ(cloud.add(TactileImageFeatures{{Eigen::Vector3d(0.006, 0, 0), Eigen::Vector3d(0, 0.004, 0)},
                                           {constant_fpfh(5.0f), constant_fpfh(100.0f)},
                                           {true, false}}),
            1u);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.counters()[0], 1);
  EXPECT_FLOAT_EQ(cloud.features()[0][0], 1.0f);
  EXPECT_FLOAT_EQ(cloud.features()[1][0], 5.0f);
  EXPECT_EQ(cloud.find_near(Eigen::Vector3d(0.0059, 0, 0)), 1);
  EXPECT_EQ(cloud.find_near(Eigen::Vector3d(0.02, 0, 0)), -1);
  EXPECT_THROW(cloud.add(TactileImageFeatures{{Eigen::Vector3d::Zero()}, {}, {true}}), std::invalid_argument);
}

TEST(TactileFeatureCloud, ImageFeaturesComeFromTheImagesOwnPoints) {
  // A 9 x 9 flat patch at 2 mm spacing: its own FPFH, and the border flags become `use`.
  geometry::Cloud pts;
  std::vector<bool> border;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) {
      pts.emplace_back(0.002 * i, 0.002 * j, 0.0);
      border.push_back(i == 0 || j == 0 || i == 8 || j == 8);
    }
  const auto img = tactile_image_features(pts, border, Eigen::Vector3d(0.008, 0.008, 0.05), FeatureParams{});
  ASSERT_EQ(img.features.size(), pts.size());
  EXPECT_FALSE(img.use[0]);
  EXPECT_TRUE(img.use[4 * 9 + 4]);
  // Same as computing FPFH on these points alone.
  const auto direct =
      compute_fpfh(pts, FeatureParams{}, geometry::Cloud{Eigen::Vector3d(0.008, 0.008, 0.05)});
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(img.features[i], direct[i]);
  TactileFeatureCloud cloud(0.005);
  const std::size_t appended = cloud.add(img);
  EXPECT_EQ(appended, cloud.size());
  EXPECT_GT(appended, 0u);
  EXPECT_LT(appended, 49u);  // interior points 2 mm apart share 5 mm vicinities
  int fused = 0;
  for (int c : cloud.counters()) fused += c;
  EXPECT_EQ(fused, 49);  // the 7 x 7 interior sensels, each fused once
  for (const auto& p : cloud.points())
    EXPECT_TRUE(p.x() > 0.001 && p.x() < 0.015 && p.y() > 0.001 && p.y() < 0.015);
}

}  // namespace
}  // namespace haptoscope::features
