#pragma once
// One BRICPSF filter per region against the part database (thesis §9.3.2, METHOD.md §9): a New
// region starts a filter from Batch RANSAC on its input cloud; a Modified region evolves it (ICP
// limited to the maximum pose change, Eq 5.1, Psi split with a fresh Batch RANSAC: Algorithm 1); an
// Unchanged region is not evolved; a Merged region starts a new filter from Batch RANSAC plus the
// hypotheses of its Deleted source regions, taken in proportion to the sources' point counts, all
// re-weighted with Eq 5.1 on the merged region's cloud. Hypotheses are part matches: object = part
// index of the PartDatabase, T_world_object = T_world_part.

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/parts/part_database.hpp"
#include "core/parts/part_params.hpp"
#include "core/recognition/recognizer.hpp"

namespace haptoscope::parts {

struct RegionInput {
  int step = 0;
  const geometry::Cloud* points = nullptr;      // the region's segmented cloud (world)
  const geometry::Cloud* free_cloud = nullptr;  // PC_free,t (world; may be empty)
  // Per point of `points`: Tactile-Image features (§9.1), used when params.tactile_image_features;
  // nullptr or another size: the FPFH of the region cloud.
  const std::vector<features::Fpfh>* features = nullptr;
  // Per point of `points`: the pads' normals (mapping::StepMaps::cumulative_normals), used when
  // params.tactile_normals; nullptr or another size: normals estimated from the region cloud.
  const std::vector<Eigen::Vector3d>* normals = nullptr;
};

// A Deleted region's state handed to the Merged region that absorbed it.
struct MergeSource {
  std::vector<recognition::TrackedHypothesis> hypotheses;  // best first
  int points = 0;                                          // its input cloud's size
};

class RegionFilter {
 public:
  RegionFilter(const PartDatabase& parts, const recognition::RecognitionParams& params, std::uint64_t seed,
               const PartSearchParams& search = {});

  // New: the state is the top np of Batch RANSAC.
  void start(const RegionInput& input, const std::atomic<bool>* cancel = nullptr);
  // Merged: Batch RANSAC fills (1 - Psi) np; the sources fill Psi np in proportion to their point
  // counts (their best first); every hypothesis re-weighted with Eq 5.1 on this region's cloud.
  void start_merged(const RegionInput& input, const std::vector<MergeSource>& sources,
                    const std::atomic<bool>* cancel = nullptr);
  // Modified: Algorithm 1 (ICP-evolved state + Batch RANSAC, Psi split).
  void evolve(const RegionInput& input, const std::atomic<bool>* cancel = nullptr);

  [[nodiscard]] const std::vector<recognition::TrackedHypothesis>& state() const { return state_; }
  [[nodiscard]] int last_points() const { return last_points_; }
  [[nodiscard]] const recognition::StageTimes& last_times() const { return times_; }

 private:
  [[nodiscard]] std::vector<recognition::TrackedHypothesis> ransac(const RegionInput& input, std::size_t keep,
                                                                   const std::atomic<bool>* cancel);
  const PartDatabase& parts_;
  recognition::RecognitionParams params_;
  PartSearchParams search_;
  std::uint64_t base_;
  std::int64_t next_id_ = 0;
  std::vector<recognition::TrackedHypothesis> state_;
  int last_points_ = 0;
  recognition::StageTimes times_;
  void assign_ids_and_record(std::vector<recognition::TrackedHypothesis>& ranked, int step);
};

}  // namespace haptoscope::parts
