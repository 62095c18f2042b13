// Corrosion: worn patches near sharp edges (or anywhere on smooth objects), deterministic per seed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/sim/corrosion.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::sim {
namespace {

// Distance from p to the nearest of the 12 edges of an axis-aligned box centred at the origin.
double distance_to_box_edges(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  double best = INFINITY;
  for (int axis = 0; axis < 3; ++axis) {  // edges parallel to `axis`
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (double sa : {-1.0, 1.0}) {
      for (double sb : {-1.0, 1.0}) {
        const double da = p[a] - sa * half[a], db = p[b] - sb * half[b];
        const double along = std::max(0.0, std::abs(p[axis]) - half[axis]);
        best = std::min(best, std::sqrt(da * da + db * db + along * along));
      }
    }
  }
  return best;
}

TEST(Corrosion, SharpEdgesOfCubeAndNoneOfSphere) {
  EXPECT_EQ(sharp_edges(make_box(Eigen::Vector3d(0.1, 0.1, 0.1)), 30.0).size(), 12u);  // not the diagonals
  EXPECT_TRUE(sharp_edges(make_icosphere(0.05, 3), 30.0).empty());
}

TEST(Corrosion, CubeLosesAreaNearItsEdges) {
  const Eigen::Vector3d size(0.1, 0.08, 0.06);
  const Mesh box = make_box(size);
  const CorrosionParams params;  // 8 mm patches on 30 % of the edge length
  const Mesh worn = corrode(box, params, 7);
  const double before = surface_area(box), after = surface_area(worn);
  // 12 edges, 0.96 m of edge: ~18 patches of up to pi r^2 ~ 2e-4 m^2 each (overlaps reduce it).
  EXPECT_LT(after, before * 0.98);
  EXPECT_GT(after, before * 0.85);
  // Every removed triangle was near a sharp edge: compare against the refined, uncorroded surface.
  CorrosionParams none = params;
  none.edge_share = 0.0;
  const Mesh fine = corrode(box, none, 7);
  EXPECT_NEAR(surface_area(fine), before, 1e-12);
  EXPECT_GT(fine.triangles.size(), worn.triangles.size());
  const double reach = params.patch_radius * (1.0 + params.centre_offset) + params.patch_radius / 2;
  std::vector<Eigen::Vector3d> kept;
  for (const auto& t : worn.triangles) {
    kept.push_back((worn.vertices[t[0]] + worn.vertices[t[1]] + worn.vertices[t[2]]) / 3.0);
  }
  auto key = [](const Eigen::Vector3d& c) {
    return std::array<long long, 3>{std::llround(c.x() * 1e9), std::llround(c.y() * 1e9),
                                    std::llround(c.z() * 1e9)};
  };
  std::vector<std::array<long long, 3>> kept_keys;
  for (const auto& c : kept) kept_keys.push_back(key(c));
  std::sort(kept_keys.begin(), kept_keys.end());
  int removed = 0;
  for (const auto& t : fine.triangles) {
    const Eigen::Vector3d c = (fine.vertices[t[0]] + fine.vertices[t[1]] + fine.vertices[t[2]]) / 3.0;
    if (std::binary_search(kept_keys.begin(), kept_keys.end(), key(c))) continue;
    ++removed;
    EXPECT_LT(distance_to_box_edges(c, size / 2), reach);
  }
  EXPECT_EQ(removed, static_cast<int>(fine.triangles.size() - worn.triangles.size()));
}

TEST(Corrosion, SameSeedSameResultOtherSeedDiffers) {
  const Mesh box = make_box(Eigen::Vector3d(0.1, 0.1, 0.1));
  const Mesh a = corrode(box, {}, 3), b = corrode(box, {}, 3), c = corrode(box, {}, 4);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_NE(surface_area(a), surface_area(c));
}

TEST(Corrosion, SmoothSphereLosesRandomPatches) {
  const Mesh sphere = make_icosphere(0.05, 3);  // ~6 mm edges: no sharp edges at 30 deg
  const Mesh worn = corrode(sphere, {}, 11);
  const double share = 1.0 - surface_area(worn) / surface_area(sphere);
  EXPECT_GT(share, 0.03);  // target 10 %, minus overlaps and radius jitter
  EXPECT_LT(share, 0.15);
}

}  // namespace
}  // namespace haptoscope::sim
