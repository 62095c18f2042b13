// Tactile-Image features on the points of PC_cum (thesis §9.1.2, features/tactile_feature_fusion.hpp):
// Eq 9.1 running mean on hand-computed cases, one observation per image and point, the image border.

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/features/tactile_feature_fusion.hpp"
#include "tests/features/fpfh_test_util.hpp"

namespace haptoscope::features {
namespace {

using testing::constant_fpfh;

TEST(TactileFeatureFusion, Eq91RunningMeanOnHandComputedCases) {
  // counter 0: the feature becomes the observation.
  Fpfh f = constant_fpfh(123.0f);
  running_mean_update(f, 0, constant_fpfh(6.0f));
  EXPECT_FLOAT_EQ(f[0], 6.0f);
  // counter 1: (1 * 6 + 12) / 2 = 9; counter 2: (2 * 9 + 0) / 3 = 6; counter 3: (3 * 6 + 10) / 4 = 7.
  running_mean_update(f, 1, constant_fpfh(12.0f));
  EXPECT_FLOAT_EQ(f[5], 9.0f);
  running_mean_update(f, 2, constant_fpfh(0.0f));
  EXPECT_FLOAT_EQ(f[17], 6.0f);
  running_mean_update(f, 3, constant_fpfh(10.0f));
  for (int b = 0; b < kFpfhSize; ++b) EXPECT_FLOAT_EQ(f[b], 7.0f) << "bin " << b;  // = mean(6, 12, 0, 10)
  // Bins are independent: a ramp observation after a constant one gives (4 + b) / 2 per bin.
  Fpfh g = constant_fpfh(4.0f);
  Fpfh ramp;
  for (int b = 0; b < kFpfhSize; ++b) ramp[b] = static_cast<float>(b);
  running_mean_update(g, 1, ramp);
  for (int b = 0; b < kFpfhSize; ++b) EXPECT_FLOAT_EQ(g[b], (4.0f + static_cast<float>(b)) / 2.0f);
}

TEST(TactileFeatureFusion, EachPointIsTheMeanOfTheImagesThatObservedIt) {
  TactileFeatureFusion fusion;
  fusion.resize(3);
  // Image 1 sees point 0 with one sensel (2) and point 1 with two sensels (4 and 8: one observation, 6).
  fusion.add_image({0, 1, 1}, {constant_fpfh(2.0f), constant_fpfh(4.0f), constant_fpfh(8.0f)}, {0, 0, 0});
  // Image 2 sees point 0 (5) and point 1 (3); image 3 sees point 0 (11) and grows the cloud to 4 points.
  fusion.add_image({0, 1}, {constant_fpfh(5.0f), constant_fpfh(3.0f)}, {0, 0});
  fusion.resize(4);
  fusion.add_image({0, 3}, {constant_fpfh(11.0f), constant_fpfh(1.0f)}, {0, 0});
  ASSERT_EQ(fusion.size(), 4u);
  EXPECT_EQ(fusion.counters(), (std::vector<int>{3, 2, 0, 1}));
  EXPECT_FLOAT_EQ(fusion.features()[0][0], (2.0f + 5.0f + 11.0f) / 3.0f);
  EXPECT_FLOAT_EQ(fusion.features()[1][32], (6.0f + 3.0f) / 2.0f);
  EXPECT_FLOAT_EQ(fusion.features()[2][0], 0.0f);  // never observed: all-zero
  EXPECT_FLOAT_EQ(fusion.features()[3][0], 1.0f);
  fusion.resize(2);  // never shrinks
  EXPECT_EQ(fusion.size(), 4u);
}

TEST(TactileFeatureFusion, BorderSenselsAndUnfusedPointsUpdateNothing) {
  TactileFeatureFusion fusion;
  fusion.resize(2);
  fusion.add_image({0, 1, -1}, {constant_fpfh(2.0f), constant_fpfh(50.0f), constant_fpfh(70.0f)}, {0, 1, 0});
  EXPECT_EQ(fusion.counters(), (std::vector<int>{1, 0}));
  EXPECT_FLOAT_EQ(fusion.features()[1][0], 0.0f);  // only a border sensel saw it
  // A border sensel beside an interior one of the same image in the same point: only the interior counts.
  fusion.add_image({0, 0}, {constant_fpfh(4.0f), constant_fpfh(1000.0f)}, {0, 1});
  EXPECT_EQ(fusion.counters()[0], 2);
  EXPECT_FLOAT_EQ(fusion.features()[0][0], 3.0f);
  EXPECT_THROW(fusion.add_image({0}, {}, {0}), std::invalid_argument);
  EXPECT_THROW(fusion.add_image({5}, {constant_fpfh(1.0f)}, {0}), std::invalid_argument);
}

TEST(TactileFeatureFusion, ImageBorderIsTheFirstAndLastRowAndColumn) {
  // 4 x 3 image: sensels 0..11 row-major; only 4 (row 1, col 1) and 7 (row 2, col 1) are interior.
  std::vector<int> all;
  for (int j = 0; j < 12; ++j) all.push_back(j);
  const std::vector<std::uint8_t> b = image_border(all, 4, 3);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(b[static_cast<std::size_t>(j)], j == 4 || j == 7 ? 0 : 1) << j;
  // Only the sensels in contact are listed; the border is the image's, not the contact patch's.
  EXPECT_EQ(image_border({4}, 4, 3), (std::vector<std::uint8_t>{0}));
  EXPECT_EQ(image_border({4, 5}, 4, 3), (std::vector<std::uint8_t>{0, 1}));
}

}  // namespace
}  // namespace haptoscope::features
