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

  // Brute force over every res_free cube whose centre lies in B: it has a point (at its centre)
  // exactly when all of its m^3 cells are free; no other point exists.
  const double rf = map.res_free();
  const int m = static_cast<int>(std::lround(rf / kRes));
  ASSERT_EQ(m, 4);
  std::set<std::tuple<int, int, int>> expected;
  std::set<std::tuple<int, int, int>> partly_free;
  const auto cube_lo = [&](int a) { return static_cast<int>(std::floor(box.min()[a] / rf)) - 1; };
  const auto cube_hi = [&](int a) { return static_cast<int>(std::floor(box.max()[a] / rf)) + 1; };
  for (int cx = cube_lo(0); cx <= cube_hi(0); ++cx)
    for (int cy = cube_lo(1); cy <= cube_hi(1); ++cy)
      for (int cz = cube_lo(2); cz <= cube_hi(2); ++cz) {
        const Vec3 centre = (Eigen::Vector3d(cx, cy, cz).array() + 0.5) * rf;
        if (!box.contains(centre)) continue;
        int n_free = 0;
        for (int i = 0; i < m; ++i)
          for (int j = 0; j < m; ++j)
            for (int k = 0; k < m; ++k)
              n_free += map.is_free(centre_of({cx * m + i, cy * m + j, cz * m + k}));
        if (n_free == m * m * m)
          expected.emplace(cx, cy, cz);
        else if (n_free > 0)
          partly_free.emplace(cx, cy, cz);
      }
  std::set<std::tuple<int, int, int>> cubes;
  for (const Vec3& p : free) {
    EXPECT_TRUE(box.contains(p));
    const auto cube =
        std::make_tuple(static_cast<int>(std::floor(p.x() / rf)), static_cast<int>(std::floor(p.y() / rf)),
                        static_cast<int>(std::floor(p.z() / rf)));
    const auto [cx, cy, cz] = cube;
    EXPECT_LT((p - (Eigen::Vector3d(cx, cy, cz).array() + 0.5).matrix() * rf).norm(), 1e-9)
        << "not the centre";
    EXPECT_TRUE(cubes.insert(cube).second) << "two points in one res_free cube";
  }
  EXPECT_EQ(cubes, expected);
  // The known box [-13, 22] x [-4, 9] x [2, 17] holds whole cubes x -3..4, y -1..1, z 1..3 (one of
  // them holds the contact); the scattered cells make partly free cubes, which give nothing.
  EXPECT_EQ(expected.size(), 8u * 3u * 3u - 1u);
  EXPECT_GT(partly_free.size(), 50u);
  // The contact's cube (cells 4..7) is partly free: no point in it.
  EXPECT_EQ(expected.count({1, 1, 1}), 0u);
  for (const Vec3& p : free) EXPECT_GT((p - contact).cwiseAbs().maxCoeff(), 0.5 * rf - 1e-9);
}

// A cube with one occupied cell, or one unknown cell, and its other 63 cells free, gives no point;
// once it is wholly free it gives its centre (analytic: cube (1, 0, -1) -> (0.06, 0.02, -0.02)).
TEST(FreeSpaceMap, OnlyWhollyFreeCubesGiveAPointAtTheirCentre) {
  Box box;
  box.center = Vec3(0.06, 0.02, -0.02);
  box.size = Vec3(0.03, 0.03, 0.03);  // holds the centre of cube (1, 0, -1) only
  const Eigen::Vector3i lo(4, 0, -4);
  const Eigen::Vector3i hi(7, 3, -1);
  const Vec3 surface = centre_of({6, 2, -3});  // an object-surface cell inside the cube

  FreeSpaceMap occupied;  // 63 cells free, one holding a contact
  (void)occupied.update({surface}, samples_in_cells(lo, hi));
  EXPECT_TRUE(occupied.is_occupied(surface));
  EXPECT_TRUE(occupied.free_space_cloud(box).empty());

  FreeSpaceMap unknown;  // 63 cells free, one never observed
  session::FreeSpace fs = samples_in_cells(lo, hi);
  fs.points.erase(
      std::remove_if(fs.points.begin(), fs.points.end(),
                     [&](const Eigen::Vector3f& p) { return (p.cast<double>() - surface).norm() < 1e-6; }),
      fs.points.end());
  ASSERT_EQ(fs.points.size(), 63u);
  (void)unknown.update({}, fs);
  EXPECT_FALSE(unknown.is_known(surface));
  EXPECT_TRUE(unknown.free_space_cloud(box).empty());

  // The occupied neighbour next door (cell x = 8, outside the cube) does not stop a wholly free cube.
  FreeSpaceMap whole;
  (void)whole.update({centre_of({8, 2, -3})}, samples_in_cells(lo, hi));
  const Cloud free = whole.free_space_cloud(box);
  ASSERT_EQ(free.size(), 1u);
  EXPECT_LT((free.front() - Vec3(0.06, 0.02, -0.02)).norm(), 1e-12);
  // Eq 5.3 consistency: the nearest surface point is at least d_thresh = res_free / 2 away.
  EXPECT_GE((free.front() - centre_of({8, 2, -3})).norm(), 0.5 * whole.res_free());

  // The lost-and-found cell: marked free later, the occupied map's cube becomes wholly free once
  // the misses outweigh the hit (0.7 hit = +0.85 log-odds, 0.4 miss = -0.41 each: three misses).
  session::FreeSpace again;
  again.points = {surface.cast<float>()};
  for (int i = 0; i < 3; ++i) (void)occupied.update({}, again);
  EXPECT_TRUE(occupied.is_free(surface));
  EXPECT_EQ(occupied.free_space_cloud(box).size(), 1u);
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
  // Cubes whose centre is in B: x centres 0.06, 0.10, 0.14 (0.02 and 0.18 are outside), y = z = 0.02;
  // each is wholly free (cells 4..15 along x, 0..3 along y and z), including cells outside B.
  ASSERT_EQ(free.size(), 3u);
  EXPECT_LT((free[0] - Vec3(0.06, 0.02, 0.02)).norm(), 1e-12);
  EXPECT_LT((free[1] - Vec3(0.10, 0.02, 0.02)).norm(), 1e-12);
  EXPECT_LT((free[2] - Vec3(0.14, 0.02, 0.02)).norm(), 1e-12);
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
  // A wholly free block so the cloud is not empty (scattered samples leave no cube wholly free).
  const session::FreeSpace block = samples_in_cells({-8, -8, -8}, {7, 7, 7});
  fs.points.insert(fs.points.end(), block.points.begin(), block.points.end());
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
