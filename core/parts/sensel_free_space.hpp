#pragma once
// Single-sensor free space at sensel resolution, for the part filters (thesis §8.6, METHOD.md §2;
// project choice, docs/parts.md "Sensel free space"). §8.6's free space of one sensor is the rays
// cast backwards from the base of every sensel plus the rays of the non-contacting sensels through
// the foam (sim::sensel_free_rays, recorded in every step's FreeSpace). The mapping folds them into
// the OctoMap and PC_free keeps one point per wholly free res_free cube (1 cm for parts): next to the
// surface a pad pressed on no cube is wholly free, so PC_free says nothing about where the surface
// ends beside a contact. A region (an edge strip) then fits every larger part that contains it equally
// well (docs/parts.md "Diagnosis"). Here the rays themselves are sampled every `spacing` along their
// length, one point per `leaf` voxel, and a sample within `contact_clearance` of a contact point of
// PC_cum is dropped (a surface another step touched there: the per-step EEF error of ~2 mm, as
// OctoMap's "a cell holding a contact is not free"). Used in Eq 5.3 / 5.4 as PC_free of the part
// filters, with d_thresh of the order of `spacing`.

#include <cstdint>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::parts {

struct SenselFreeParams {
  double spacing = 0.002;            // m: samples along each ray
  double leaf = 0.002;               // m: one sample per voxel of this side (the voxel's centre)
  double contact_clearance = 0.003;  // m: samples this near a PC_cum point are not free
  double own_clearance = 0.005;      // m: samples this near a contact point of their own step are dropped
};

class SenselFreeSpace {
 public:
  explicit SenselFreeSpace(const SenselFreeParams& params = {}) : params_(params) {}

  // The rays of one step (origins / ends pairwise; extra entries of the longer list are ignored) and
  // that step's contact points (world): samples within own_clearance of them are not kept (next to
  // a contact the surface may curve away within a sensel; that is not evidence of its absence).
  void add(const session::FreeSpace& free_space, const geometry::Cloud& step_contacts);

  // The samples (voxel centres, sorted by voxel key) with no point of `contact_cloud` within
  // contact_clearance.
  [[nodiscard]] geometry::Cloud cloud(const geometry::Cloud& contact_cloud) const;

  [[nodiscard]] std::size_t voxels() const { return keys_.size(); }
  [[nodiscard]] const SenselFreeParams& params() const { return params_; }

 private:
  SenselFreeParams params_;
  std::vector<std::uint64_t> keys_;  // sorted, unique
};

}  // namespace haptoscope::parts
