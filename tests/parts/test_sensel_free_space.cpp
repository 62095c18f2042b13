// Single-sensor free space at sensel resolution (sensel_free_space.hpp): ray samples on a voxel
// lattice, nothing near the step's own contacts or near PC_cum.

#include <gtest/gtest.h>

#include <cmath>

#include "core/parts/sensel_free_space.hpp"

namespace haptoscope::parts {
namespace {

session::FreeSpace one_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& e) {
  session::FreeSpace fs;
  fs.ray_origins.push_back(o);
  fs.ray_ends.push_back(e);
  return fs;
}

TEST(SenselFreeSpace, SamplesEveryVoxelAlongARay) {
  SenselFreeParams p;
  p.spacing = 0.001;
  p.leaf = 0.002;
  SenselFreeSpace space(p);
  // 2 cm along x inside one row of voxels: 10 voxels (x in [0, 0.02) plus the end voxel at 0.02).
  space.add(one_ray({0.0001f, 0.0011f, 0.0011f}, {0.0201f, 0.0011f, 0.0011f}), {});
  const geometry::Cloud c = space.cloud({});
  ASSERT_EQ(c.size(), 11u);
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(c[i].x(), 0.001 + 0.002 * static_cast<double>(i), 1e-9);  // voxel centres, sorted
    EXPECT_NEAR(c[i].y(), 0.001, 1e-9);
    EXPECT_NEAR(c[i].z(), 0.001, 1e-9);
  }
  // The same ray again adds nothing.
  space.add(one_ray({0.0001f, 0.0011f, 0.0011f}, {0.0201f, 0.0011f, 0.0011f}), {});
  EXPECT_EQ(space.voxels(), 11u);
}

TEST(SenselFreeSpace, NothingNearOwnContactsOrNearTheContactCloud) {
  SenselFreeParams p;
  p.spacing = 0.001;
  p.leaf = 0.002;
  p.own_clearance = 0.005;
  p.contact_clearance = 0.003;
  SenselFreeSpace space(p);
  const geometry::Cloud own{{0.0, 0.0, 0.0}};
  space.add(one_ray({-0.02f, 0.0f, 0.0f}, {0.02f, 0.0f, 0.0f}), own);
  const geometry::Cloud pc_cum{{0.015, 0.0, 0.0}};
  for (const auto& q : space.cloud(pc_cum)) {
    EXPECT_GT(std::abs(q.x()), 0.005 - 0.002);  // voxel centres of samples beyond own_clearance
    EXPECT_GT((q - pc_cum[0]).norm(), 0.003);
  }
  // Without the contact cloud the samples near x = 0.015 are back.
  bool near = false;
  for (const auto& q : space.cloud({})) near = near || (q - pc_cum[0]).norm() <= 0.003;
  EXPECT_TRUE(near);
}

}  // namespace
}  // namespace haptoscope::parts
