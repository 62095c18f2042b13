// PointGrid: the indices within a sphere, ascending, against brute force.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/geometry/point_grid.hpp"

namespace haptoscope::geometry {
namespace {

std::vector<int> brute_force(const Cloud& pts, const Vec3& c, double r) {
  std::vector<int> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - c).squaredNorm() <= r * r) out.push_back(static_cast<int>(i));
  return out;
}

TEST(PointGrid, CandidatesEqualBruteForceAscending) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Cloud pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), 0.3 * u(rng));
  const PointGrid grid(pts, 0.04);
  EXPECT_EQ(grid.size(), pts.size());
  std::vector<int> got;
  for (int q = 0; q < 200; ++q) {
    const Vec3 c(1.4 * u(rng), 1.4 * u(rng), u(rng));  // some spheres miss the cloud entirely
    const double r = 0.3 * (u(rng) + 0.5);
    grid.candidates(c, r, got);
    EXPECT_EQ(got, brute_force(pts, c, r)) << "query " << q;
  }
}

TEST(PointGrid, EmptyCloudBadCellAndNonFinitePoints) {
  std::vector<int> got{7};
  PointGrid().candidates(Vec3::Zero(), 1.0, got);
  EXPECT_TRUE(got.empty());
  const Cloud pts{Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0), Vec3(0.01, 0, 0)};
  PointGrid(pts, 0.0).candidates(Vec3::Zero(), 1.0, got);  // cell <= 0: an empty grid
  EXPECT_TRUE(got.empty());
  const PointGrid grid(pts, 0.04);
  grid.candidates(Vec3::Zero(), 1.0, got);
  EXPECT_EQ(got, (std::vector<int>{0, 2}));  // the NaN point is never returned
  grid.candidates(Vec3::Zero(), -1.0, got);
  EXPECT_TRUE(got.empty());
}

TEST(PointGrid, HugeExtentCoarsensCellsWithSameResult) {
  Cloud pts{Vec3(-1e4, 0, 0), Vec3(1e4, 0, 0), Vec3(0.5, 0, 0), Vec3(0.6, 0, 0)};
  const PointGrid grid(pts, 0.01);  // 2e6 cells per axis would be requested
  std::vector<int> got;
  grid.candidates(Vec3(0.55, 0, 0), 0.06, got);
  EXPECT_EQ(got, (std::vector<int>{2, 3}));
}

}  // namespace
}  // namespace haptoscope::geometry
