// OctoMap free space (§3.5) and the free-space cloud of Eq 3.4 against brute-force references.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "core/mapping/free_space_map.hpp"

namespace haptoscope::mapping {
namespace {

using geometry::Cloud;
using geometry::Vec3;

constexpr double kRes = 0.01;

// Cell index of a coordinate at kRes (cells are [i res, (i + 1) res)).
Eigen::Vector3i cell_of(const Vec3& p) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / kRes)),
                         static_cast<int>(std::floor(p.y() / kRes)),
                         static_cast<int>(std::floor(p.z() / kRes)));
}
Vec3 centre_of(const Eigen::Vector3i& c) { return (c.cast<double>().array() + 0.5) * kRes; }

// Free samples at every cell centre of the cell box [lo, hi] (inclusive).
session::FreeSpace samples_in_cells(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  session::FreeSpace fs;
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) fs.points.push_back(centre_of({x, y, z}).cast<float>());
  return fs;
}

TEST(FreeSpaceMap, SamplesMarkTheirCellsFreeAndContactsStayOccupied) {
  FreeSpaceMap map;
  EXPECT_DOUBLE_EQ(map.resolution(), 0.01);
  EXPECT_DOUBLE_EQ(map.res_free(), 0.04);
  session::FreeSpace fs;
  fs.points = {Eigen::Vector3f(0.0151f, 0.0051f, 0.0051f), Eigen::Vector3f(0.0351f, 0.0051f, 0.0051f)};
  // The contact shares its cell with the second sample: same step, so the cell is not free.
  const FreeSpaceUpdate u = map.update({Vec3(0.032, 0.002, 0.008)}, fs);
  EXPECT_EQ(u.occupied_cells, 1);
  EXPECT_EQ(u.free_cells, 1);
  EXPECT_TRUE(map.is_free(Vec3(0.011, 0.001, 0.001)));
  EXPECT_FALSE(map.is_free(Vec3(0.031, 0.001, 0.001)));
  EXPECT_TRUE(map.is_occupied(Vec3(0.031, 0.001, 0.001)));
  EXPECT_FALSE(map.is_known(Vec3(0.021, 0.001, 0.001)));
  EXPECT_FALSE(map.is_free(Vec3(0.021, 0.001, 0.001)));  // unknown is not free
  // A later step that only sees the cell free once does not outweigh the contact (0.7 hit, 0.4 miss).
  session::FreeSpace again;
  again.points = {Eigen::Vector3f(0.0351f, 0.0051f, 0.0051f)};
  (void)map.update({}, again);
  EXPECT_TRUE(map.is_occupied(Vec3(0.031, 0.001, 0.001)));
}

TEST(FreeSpaceMap, RaysMarkCellsFreeAlongTheirLengthNotTheEndCellAndNotBeyond) {
  FreeSpaceMap map;
  session::FreeSpace fs;
  fs.ray_origins = {Eigen::Vector3f(0.005f, 0.005f, 0.005f)};
  fs.ray_ends = {Eigen::Vector3f(0.0855f, 0.005f, 0.005f)};  // in cell 8
  const FreeSpaceUpdate u = map.update({}, fs);
  EXPECT_EQ(u.free_cells, 8);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(map.is_free(centre_of({i, 0, 0}))) << i;
  EXPECT_FALSE(map.is_known(centre_of({8, 0, 0})));  // end cell: neither free nor occupied
  EXPECT_FALSE(map.is_known(centre_of({9, 0, 0})));
  EXPECT_FALSE(map.is_known(centre_of({-1, 0, 0})));
  EXPECT_FALSE(map.is_known(centre_of({3, 1, 0})));

  // A diagonal ray: every cell it crosses (brute force: dense samples along the segment) is free.
  FreeSpaceMap diag;
  session::FreeSpace d;
  const Eigen::Vector3f o(0.0012f, 0.0033f, -0.0071f);
  const Eigen::Vector3f e(0.0611f, 0.0422f, 0.0305f);
  d.ray_origins = {o};
  d.ray_ends = {e};
  (void)diag.update({}, d);
  const Eigen::Vector3i end_cell = cell_of(e.cast<double>());
  for (int k = 0; k <= 1000; ++k) {
    const Vec3 p = (o + (e - o) * (k / 1000.0f)).cast<double>();
    if (cell_of(p) == end_cell) continue;
    EXPECT_TRUE(diag.is_free(p)) << k;
  }
  EXPECT_FALSE(diag.is_known(e.cast<double>()));
}

TEST(FreeSpaceMap, FreeSpaceCloudMatchesABruteForceReference) {
  FreeSpaceMap map;
  // A known box of free cells [-13, 22] x [-4, 9] x [2, 17] and a few scattered free cells, one
  // contact cell inside the box.
  session::FreeSpace fs = samples_in_cells({-13, -4, 2}, {22, 9, 17});
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> u(-40, 40);
  for (int i = 0; i < 300; ++i) fs.points.push_back(centre_of({u(rng), u(rng), u(rng)}).cast<float>());
  const Vec3 contact = centre_of({5, 5, 5});
  (void)map.update({contact}, fs);

  // B from a hand-made contact cloud: centroid (0.003, 0.011, 0.071), size 0.43 x 0.42 x 0.41.
  const Cloud cloud{Vec3(-0.012, 0.001, 0.066), Vec3(0.018, 0.021, 0.076)};
  const Box box = map.box(cloud);
  EXPECT_LT((box.size - Vec3(0.43, 0.42, 0.41)).norm(), 1e-12);
  const Cloud free = map.free_space_cloud(cloud);
  ASSERT_FALSE(free.empty());

  // Every point lies in a free cell (at its centre) inside B, and no two share a res_free cube.
  const double rf = map.res_free();
  std::set<std::tuple<int, int, int>> cubes;
  for (const Vec3& p : free) {
    EXPECT_TRUE(box.contains(p));
    EXPECT_TRUE(map.is_free(p));
    EXPECT_LT((map.cell_center(p) - p).norm(), 1e-9);
    const auto cube =
        std::make_tuple(static_cast<int>(std::floor(p.x() / rf)), static_cast<int>(std::floor(p.y() / rf)),
                        static_cast<int>(std::floor(p.z() / rf)));
    EXPECT_TRUE(cubes.insert(cube).second) << "two points in one res_free cube";
  }

  // Brute force over every cell centre in B: the cubes holding a free cell are exactly those with a
  // point, and a cube whose cells are all free and all in B has its point next to the cube centre.
  const int m = static_cast<int>(std::lround(rf / kRes));
  std::set<std::tuple<int, int, int>> expected;
  const Eigen::Vector3i lo = cell_of(box.min()) - Eigen::Vector3i::Ones();
  const Eigen::Vector3i hi = cell_of(box.max()) + Eigen::Vector3i::Ones();
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const Vec3 c = centre_of({x, y, z});
        if (!box.contains(c) || !map.is_free(c)) continue;
        expected.emplace(static_cast<int>(std::floor(c.x() / rf)), static_cast<int>(std::floor(c.y() / rf)),
                         static_cast<int>(std::floor(c.z() / rf)));
      }
  EXPECT_EQ(cubes, expected);

  int fully_free = 0;
  for (const auto& [cx, cy, cz] : expected) {
    bool all = true;
    for (int i = 0; i < m && all; ++i)
      for (int j = 0; j < m && all; ++j)
        for (int k = 0; k < m && all; ++k) {
          const Vec3 c = centre_of({cx * m + i, cy * m + j, cz * m + k});
          all = box.contains(c) && map.is_free(c);
        }
    if (!all) continue;
    ++fully_free;
    const Vec3 cube_centre = (Eigen::Vector3d(cx, cy, cz).array() + 0.5) * rf;
    const auto n = std::count_if(free.begin(), free.end(), [&](const Vec3& p) {
      return (p - cube_centre).cwiseAbs().maxCoeff() < 0.5 * rf;
    });
    EXPECT_EQ(n, 1);
    // The chosen cell is one of the 8 cells touching the cube centre, the lowest index one.
    const auto it = std::find_if(free.begin(), free.end(), [&](const Vec3& p) {
      return (p - cube_centre).cwiseAbs().maxCoeff() < 0.5 * rf;
    });
    ASSERT_NE(it, free.end());
    EXPECT_LT((*it - (cube_centre - Vec3::Constant(0.5 * kRes))).norm(), 1e-9);
  }
  // The known box covers at least cubes fully inside it (x: 4..4*5-1 cells etc.).
  EXPECT_GE(fully_free, 4 * 2 * 2);
  // The contact cube still has a point (its other cells are free), but not at the contact cell.
  for (const Vec3& p : free) EXPECT_GT((p - contact).norm(), 1e-6);
}

TEST(FreeSpaceMap, FreeSpaceCloudIsEmptyWithoutContactsAndClipsToTheBox) {
  FreeSpaceMap map;
  (void)map.update({}, samples_in_cells({0, 0, 0}, {60, 3, 3}));  // free cells x in [0, 0.61)
  EXPECT_TRUE(map.free_space_cloud(Cloud{}).empty());
  Box box;
  box.center = Vec3(0.1, 0.02, 0.02);
  box.size = Vec3(0.1, 0.04, 0.04);  // x in [0.05, 0.15]
  const Cloud free = map.free_space_cloud(box);
  ASSERT_FALSE(free.empty());
  for (const Vec3& p : free) EXPECT_TRUE(box.contains(p));
  // Cubes along x: [0.04, 0.08) (cells 5..7 in B), [0.08, 0.12), [0.12, 0.16) (cells 12..14).
  EXPECT_EQ(free.size(), 3u);
  EXPECT_NEAR(free.front().x(), 0.055, 1e-9);  // nearest cell in B to the cube centre 0.06
  EXPECT_NEAR(free.back().x(), 0.135, 1e-9);
}

TEST(FreeSpaceMap, PrunedLeavesGiveTheSameCloud) {
  // Fill a whole aligned 16^3-cell block free twice so OctoMap prunes it into coarse leaves; the
  // cloud must equal that of the unpruned union of the same cells (smaller blocks).
  FreeSpaceMap pruned;
  FreeSpaceMap pieces;
  for (int rep = 0; rep < 3; ++rep) (void)pruned.update({}, samples_in_cells({0, 0, 0}, {15, 15, 15}));
  for (int rep = 0; rep < 3; ++rep)
    for (int x = 0; x < 16; x += 3)
      (void)pieces.update({}, samples_in_cells({x, 0, 0}, {std::min(x + 2, 15), 15, 15}));
  (void)pieces.update({},
                      samples_in_cells({15, 15, 15}, {15, 15, 15}));  // one cell more free: no full pruning
  EXPECT_LE(pruned.leaf_count(), 8u);
  EXPECT_GT(pieces.leaf_count(), 8u);
  Box box;
  box.center = Vec3(0.081, 0.077, 0.09);
  box.size = Vec3(0.25, 0.25, 0.25);
  EXPECT_EQ(pruned.free_space_cloud(box), pieces.free_space_cloud(box));
  EXPECT_EQ(pruned.free_space_cloud(box).size(), 4u * 4u * 4u);
}

TEST(FreeSpaceMap, Deterministic) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  session::FreeSpace fs;
  Cloud contacts;
  for (int i = 0; i < 2000; ++i) fs.points.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 200; ++i) {
    fs.ray_origins.emplace_back(u(rng), u(rng), u(rng));
    fs.ray_ends.emplace_back(u(rng), u(rng), u(rng));
    contacts.emplace_back(u(rng), u(rng), u(rng));
  }
  FreeSpaceMap a;
  FreeSpaceMap b;
  (void)a.update(contacts, fs);
  (void)b.update(contacts, fs);
  EXPECT_EQ(a.leaf_count(), b.leaf_count());
  EXPECT_EQ(a.free_space_cloud(contacts), b.free_space_cloud(contacts));
  EXPECT_FALSE(a.free_space_cloud(contacts).empty());
}

}  // namespace
}  // namespace haptoscope::mapping
