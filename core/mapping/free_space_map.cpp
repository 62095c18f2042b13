#include "core/mapping/free_space_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace haptoscope::mapping {
namespace {

constexpr int kTreeDepth = 16;
constexpr int kMaxVal = 1 << (kTreeDepth - 1);  // octomap's tree_max_val: key of the cell at 0

using Cell = std::array<int, 3>;  // finest-cell index: octomap key - kMaxVal

struct CellHash {
  std::size_t operator()(const Cell& c) const noexcept {
    const auto u = [](int v) { return static_cast<std::size_t>(static_cast<std::uint32_t>(v)); };
    return (u(c[0]) * 73856093U) ^ (u(c[1]) * 19349663U) ^ (u(c[2]) * 83492791U);
  }
};

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

bool key_less(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
}

std::vector<octomap::OcTreeKey> sorted(const octomap::KeySet& set) {
  std::vector<octomap::OcTreeKey> keys(set.begin(), set.end());
  std::sort(keys.begin(), keys.end(), key_less);
  return keys;
}

}  // namespace

struct FreeSpaceMap::Impl {
  explicit Impl(const MappingParams& p) : params(p), tree(p.octomap_resolution) {
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    cells_per_cube = std::max(1, static_cast<int>(std::lround(p.res_free / p.octomap_resolution)));
  }
  bool key_of(const geometry::Vec3& p, octomap::OcTreeKey& key) const {
    return p.allFinite() && tree.coordToKeyChecked(p.x(), p.y(), p.z(), key);
  }
  const octomap::OcTreeNode* node(const geometry::Vec3& p) const {
    octomap::OcTreeKey key;
    return key_of(p, key) ? tree.search(key) : nullptr;
  }
  MappingParams params;
  octomap::OcTree tree;
  int cells_per_cube = 4;
};

FreeSpaceMap::FreeSpaceMap(const MappingParams& params) : impl_(std::make_unique<Impl>(params)) {}
FreeSpaceMap::~FreeSpaceMap() = default;
FreeSpaceMap::FreeSpaceMap(FreeSpaceMap&&) noexcept = default;
FreeSpaceMap& FreeSpaceMap::operator=(FreeSpaceMap&&) noexcept = default;

FreeSpaceUpdate FreeSpaceMap::update(const geometry::Cloud& contacts, const session::FreeSpace& free_space) {
  FreeSpaceUpdate out;
  octomap::KeySet occupied;
  octomap::KeySet free;
  octomap::OcTreeKey key;
  for (const geometry::Vec3& p : contacts) {
    if (impl_->key_of(p, key))
      occupied.insert(key);
    else
      ++out.skipped_points;
  }
  for (const Eigen::Vector3f& p : free_space.points) {
    if (impl_->key_of(p.cast<double>(), key))
      free.insert(key);
    else
      ++out.skipped_points;
  }
  const std::size_t rays = std::min(free_space.ray_origins.size(), free_space.ray_ends.size());
  octomap::KeyRay ray;
  for (std::size_t i = 0; i < rays; ++i) {
    const Eigen::Vector3f& o = free_space.ray_origins[i];
    const Eigen::Vector3f& e = free_space.ray_ends[i];
    // Cells from the origin's up to (excluding) the end's: the end cell is neither free nor occupied.
    if (!o.allFinite() || !e.allFinite() ||
        !impl_->tree.computeRayKeys(octomap::point3d(o.x(), o.y(), o.z()),
                                    octomap::point3d(e.x(), e.y(), e.z()), ray)) {
      ++out.skipped_points;
      continue;
    }
    free.insert(ray.begin(), ray.end());
  }
  for (const octomap::OcTreeKey& k : occupied) free.erase(k);

  // Sorted so the tree (and its pruning) is the same for the same input on any platform.
  for (const octomap::OcTreeKey& k : sorted(free)) impl_->tree.updateNode(k, false);
  for (const octomap::OcTreeKey& k : sorted(occupied)) impl_->tree.updateNode(k, true);
  out.occupied_cells = static_cast<int>(occupied.size());
  out.free_cells = static_cast<int>(free.size());
  return out;
}

bool FreeSpaceMap::is_free(const geometry::Vec3& p) const {
  const octomap::OcTreeNode* n = impl_->node(p);
  return n != nullptr && !impl_->tree.isNodeOccupied(n);
}

bool FreeSpaceMap::is_occupied(const geometry::Vec3& p) const {
  const octomap::OcTreeNode* n = impl_->node(p);
  return n != nullptr && impl_->tree.isNodeOccupied(n);
}

bool FreeSpaceMap::is_known(const geometry::Vec3& p) const { return impl_->node(p) != nullptr; }

geometry::Vec3 FreeSpaceMap::cell_center(const geometry::Vec3& p) const {
  octomap::OcTreeKey key;
  if (!impl_->key_of(p, key)) return geometry::Vec3::Constant(std::nan(""));
  return {impl_->tree.keyToCoord(key[0]), impl_->tree.keyToCoord(key[1]), impl_->tree.keyToCoord(key[2])};
}

double FreeSpaceMap::resolution() const { return impl_->tree.getResolution(); }
double FreeSpaceMap::res_free() const { return impl_->cells_per_cube * impl_->tree.getResolution(); }
std::size_t FreeSpaceMap::leaf_count() const { return impl_->tree.getNumLeafNodes(); }
const MappingParams& FreeSpaceMap::params() const { return impl_->params; }

Box FreeSpaceMap::box(const geometry::Cloud& contact_cloud) const {
  return free_space_box(contact_cloud, impl_->params.s_objmax);  // Eq 3.4
}

geometry::Cloud FreeSpaceMap::free_space_cloud(const geometry::Cloud& contact_cloud) const {
  return free_space_cloud(box(contact_cloud));
}

geometry::Cloud FreeSpaceMap::free_space_cloud(const Box& box) const {
  geometry::Cloud out;
  if (box.empty() || !box.center.allFinite() || !box.size.allFinite()) return out;
  const octomap::OcTree& tree = impl_->tree;
  const double res = tree.getResolution();
  const int m = impl_->cells_per_cube;
  const double rf = m * res;

  // Cubes whose centre (c + 0.5) res_free lies in B, and the finest cells they span.
  Cell cube_lo{};
  Cell cube_hi{};
  Cell lo{};
  Cell hi{};
  const int max_cube = kMaxVal / m - 1;  // whole cubes inside the octree's key range
  for (int a = 0; a < 3; ++a) {
    const double l = std::ceil(box.min()[a] / rf - 0.5);
    const double h = std::floor(box.max()[a] / rf - 0.5);
    cube_lo[a] = static_cast<int>(std::clamp(l, -double(max_cube), double(max_cube)));
    cube_hi[a] = static_cast<int>(std::clamp(h, -double(max_cube), double(max_cube)));
    if (l > h || cube_lo[a] > cube_hi[a]) return out;
    lo[a] = cube_lo[a] * m;
    hi[a] = cube_hi[a] * m + m - 1;
  }
  const auto to_key = [](const Cell& c) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(c[0] + kMaxVal),
                              static_cast<octomap::key_type>(c[1] + kMaxVal),
                              static_cast<octomap::key_type>(c[2] + kMaxVal));
  };

  // Per cube: how many of its m^3 finest cells are known free. Leaves do not overlap, so a cube is
  // wholly free exactly when the free leaves cover all of its cells (an occupied or unknown cell is
  // simply not counted).
  std::unordered_map<Cell, long long, CellHash> free_cells;
  for (auto it = tree.begin_leafs_bbx(to_key(lo), to_key(hi)), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    const int size = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));  // leaf side in cells
    const octomap::OcTreeKey key = it.getKey();
    Cell leaf_lo{};
    Cell leaf_hi{};
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      const int first = (static_cast<int>(key[a]) & ~(size - 1)) - kMaxVal;
      leaf_lo[a] = std::max(first, lo[a]);
      leaf_hi[a] = std::min(first + size - 1, hi[a]);
      inside = inside && leaf_lo[a] <= leaf_hi[a];
    }
    if (!inside) continue;
    Cell c0{};
    Cell c1{};
    for (int a = 0; a < 3; ++a) {
      c0[a] = floor_div(leaf_lo[a], m);
      c1[a] = floor_div(leaf_hi[a], m);
    }
    for (int cx = c0[0]; cx <= c1[0]; ++cx)
      for (int cy = c0[1]; cy <= c1[1]; ++cy)
        for (int cz = c0[2]; cz <= c1[2]; ++cz) {
          const Cell cube{cx, cy, cz};
          long long cells = 1;
          for (int a = 0; a < 3; ++a)
            cells *= std::min(leaf_hi[a], cube[a] * m + m - 1) - std::max(leaf_lo[a], cube[a] * m) + 1;
          free_cells[cube] += cells;
        }
  }

  const long long whole = static_cast<long long>(m) * m * m;
  std::vector<Cell> cubes;
  for (const auto& [cube, n] : free_cells)
    if (n == whole) cubes.push_back(cube);
  std::sort(cubes.begin(), cubes.end());
  out.reserve(cubes.size());
  // Eq 3.4: one point per wholly free res_free cube of B, at the cube centre.
  for (const Cell& c : cubes) out.emplace_back((c[0] + 0.5) * rf, (c[1] + 0.5) * rf, (c[2] + 0.5) * rf);
  return out;
}

}  // namespace haptoscope::mapping
