// The exit strategy (thesis §9.3.3): n_overlap / N > 0.3 and the top match quality over the threshold.

#include <gtest/gtest.h>

#include "core/parts/exit_strategy.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

// A 10 x 10 cm part (points every 5 mm: 21 x 21 = 441), placed at T; the region covers the part's
// points with x below `x_max` (part frame), measured exactly.
struct Constructed {
  geometry::Cloud part = testing::plane_patch(0.10, 0.10, 0.005);
  geometry::Pose T = geometry::pose_from_xyz_rpy(0.2, 0.1, -0.05, 0.3, 0.2, 1.1);
  geometry::Cloud region(double x_max) const {
    geometry::Cloud r;
    for (const auto& p : part)
      if (p.x() < x_max) r.push_back(T * (p + Eigen::Vector3d(0, 0, 0.001)));  // 1 mm off the surface
    return r;
  }
  double share(double x_max) const {
    int n = 0;
    for (const auto& p : part) n += p.x() < x_max ? 1 : 0;
    return static_cast<double>(n) / static_cast<double>(part.size());
  }
};

TEST(ExitStrategy, OverlapIsTheShareOfPartPointsWithAnInputPointNearby) {
  const Constructed c;
  for (double x_max : {-0.06, -0.03, 0.0, 0.03, 0.06}) {
    // overlap_distance 3 mm < the 5 mm grid step - 1 mm offset: only the covered points count.
    EXPECT_NEAR(part_overlap(c.part, c.T, c.region(x_max), 0.003), c.share(x_max), 1e-12) << x_max;
  }
  // The part placed 2 cm away from the region overlaps nothing.
  EXPECT_EQ(
      part_overlap(c.part, geometry::pose_from_xyz_rpy(0, 0, 0.02, 0, 0, 0) * c.T, c.region(0.06), 0.003),
      0.0);
  EXPECT_EQ(part_overlap(c.part, c.T, {}, 0.003), 0.0);
}

TEST(ExitStrategy, RecognisedOnlyAboveBothThresholds) {
  const Constructed c;
  ExitParams p;
  p.overlap_distance = 0.003;
  // x < -0.0275 covers 5 of 21 columns (23.8 %): below 0.3 whatever the quality.
  ExitDecision d = exit_decision(c.part, c.T, 0.99, c.region(-0.0275), p);
  EXPECT_NEAR(d.overlap, 5.0 / 21.0, 1e-12);
  EXPECT_FALSE(d.recognised);
  // x < -0.0175 covers 7 columns (33.3 %): recognised with a good match ...
  d = exit_decision(c.part, c.T, 0.99, c.region(-0.0175), p);
  EXPECT_NEAR(d.overlap, 7.0 / 21.0, 1e-12);
  EXPECT_TRUE(d.recognised);
  // ... not with a match of low quality (Eq 5.1 weight under part_quality_min) ...
  EXPECT_FALSE(exit_decision(c.part, c.T, 0.4, c.region(-0.0175), p).recognised);
  // ... and not at the wrong pose (the part shifted 1 cm off the surface covers nothing).
  EXPECT_FALSE(
      exit_decision(c.part, c.T * geometry::pose_from_xyz_rpy(0, 0, 0.01, 0, 0, 0), 0.99, c.region(0.06), p)
          .recognised);
}

}  // namespace
}  // namespace haptoscope::parts
