// Eq 3.4: the box B around the cumulative cloud.

#include <gtest/gtest.h>

#include "core/mapping/free_space_box.hpp"

namespace haptoscope::mapping {
namespace {

using geometry::Vec3;

TEST(FreeSpaceBox, Eq34GrowsTheContactBoxByTwiceSObjmaxAroundTheCentroid) {
  // B^cont = 0.1 x 0.04 x 0.02; the centroid (0.025, 0.01, 0.005) is not the centre of B^cont.
  const geometry::Cloud cloud{Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), Vec3(0.1, 0.0, 0.0),
                              Vec3(0.0, 0.04, 0.02)};
  const Box box = free_space_box(cloud, 0.2);
  EXPECT_NEAR(box.size.x(), 0.1 + 0.4, 1e-12);
  EXPECT_NEAR(box.size.y(), 0.04 + 0.4, 1e-12);
  EXPECT_NEAR(box.size.z(), 0.02 + 0.4, 1e-12);
  EXPECT_LT((box.center - Vec3(0.025, 0.01, 0.005)).norm(), 1e-12);
  EXPECT_LT((box.min() - Vec3(0.025 - 0.25, 0.01 - 0.22, 0.005 - 0.21)).norm(), 1e-12);
  EXPECT_TRUE(box.contains(Vec3(0.27, 0.0, 0.0)));
  EXPECT_FALSE(box.contains(Vec3(0.28, 0.0, 0.0)));
}

TEST(FreeSpaceBox, SinglePointAndEmptyCloud) {
  const Box one = free_space_box({Vec3(1.0, 2.0, 3.0)}, 0.2);
  EXPECT_LT((one.size - Vec3::Constant(0.4)).norm(), 1e-12);
  EXPECT_FALSE(one.empty());
  EXPECT_TRUE(free_space_box({}, 0.2).empty());
  EXPECT_TRUE(free_space_box({Vec3::Constant(std::nan(""))}, 0.2).empty());
}

}  // namespace
}  // namespace haptoscope::mapping
