#pragma once
// Free space (METHOD.md §2, thesis §3.5): an OctoMap occupancy octree (kept out of this header)
// updated per step with the contact points as occupied and the step's free space as free, and the
// free-space cloud PC_free,t of Eq 3.4.

#include <cstddef>
#include <memory>

#include "core/geometry/pose.hpp"
#include "core/mapping/free_space_box.hpp"
#include "core/mapping/mapping_params.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::mapping {

struct FreeSpaceUpdate {
  int occupied_cells = 0;  // distinct cells holding a contact point of the step
  int free_cells = 0;      // distinct cells seen free at the step (cells holding a contact excluded)
  int skipped_points = 0;  // points or rays outside the octree's range
};

class FreeSpaceMap {
 public:
  explicit FreeSpaceMap(const MappingParams& params = {});
  ~FreeSpaceMap();
  FreeSpaceMap(FreeSpaceMap&&) noexcept;
  FreeSpaceMap& operator=(FreeSpaceMap&&) noexcept;

  // One step, each distinct cell updated once (as OctoMap's insertPointCloud does):
  //  - occupied (prob_hit): the cells of `contacts`;
  //  - free (prob_miss): the cell of every swept-volume sample (the samples already fill the link
  //    volume at ~8 mm spacing, so each sample marks its own cell; a ray from a sample would invent
  //    free space outside the links), and the cells a ray crosses from its origin up to, but not
  //    including, the cell of its end (the end is a contact or the foam surface: nothing is known
  //    beyond it, and it is not marked occupied);
  //  - a cell holding a contact of this step is never marked free by the same step.
  FreeSpaceUpdate update(const geometry::Cloud& contacts, const session::FreeSpace& free_space);

  [[nodiscard]] bool is_free(const geometry::Vec3& p) const;      // known and below 0.5 occupancy
  [[nodiscard]] bool is_occupied(const geometry::Vec3& p) const;  // known and at or above 0.5
  [[nodiscard]] bool is_known(const geometry::Vec3& p) const;
  [[nodiscard]] geometry::Vec3 cell_center(const geometry::Vec3& p) const;  // of the finest cell

  [[nodiscard]] double resolution() const;  // octomap_resolution
  // res_free as used: rounded to a whole number (>= 1) of octree cells per cube side.
  [[nodiscard]] double res_free() const;
  [[nodiscard]] std::size_t leaf_count() const;
  [[nodiscard]] const MappingParams& params() const;

  // Eq 3.4 box of the cumulative cloud (free_space_box with this map's s_objmax).
  [[nodiscard]] Box box(const geometry::Cloud& contact_cloud) const;
  // PC_free,t (Eq 3.4): free leaves inside B sampled at res_free. The cubes form a fixed world
  // lattice of side res_free aligned with the octree cells (so points do not jitter as the centroid
  // moves); a cube whose centre lies in B gives one point, at the cube centre, iff it is wholly free:
  // every finest cell of it known free (no occupied and no unknown cell; cells of the cube outside B
  // count too). Decision: this is what Eq 5.3's d_thresh = res_free / 2 assumes (a point stands for a
  // whole free cube, so no observed surface lies within d_thresh of it). The earlier rule (the free
  // cell nearest the centre of any cube holding one) put points millimetres from the object surface
  // and made the true pose score below wrong ones (docs/accuracy.md). Sorted by cube index (x, then
  // y, then z); empty for an empty box.
  [[nodiscard]] geometry::Cloud free_space_cloud(const geometry::Cloud& contact_cloud) const;
  [[nodiscard]] geometry::Cloud free_space_cloud(const Box& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptoscope::mapping
