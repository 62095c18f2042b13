#pragma once
// Recognition by parts, one exploration step (thesis §9.3, Fig. 9.5): regions from the cumulative
// edges (RegionTracker), one BRICPSF filter per region against the part database (RegionFilter:
// New / Modified / Merged / Unchanged / Deleted), the exit strategy per region, part fitting
// (Algorithms 2, 3) into object hypotheses, and the request to the explorer: keep exploring the
// newest unrecognised region, or — every region recognised — go to a point of a part of the top
// object that its hypothesis does not contain yet.

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/exploration/exploration_request.hpp"
#include "core/parts/exit_strategy.hpp"
#include "core/parts/part_fitting.hpp"
#include "core/parts/region_filter.hpp"
#include "core/parts/regions.hpp"

namespace haptoscope::parts {

struct PartsStepInput {
  int step = 0;
  const mapping::CumulativeEdges* edges = nullptr;    // the cumulative edges after this step (world)
  const geometry::Cloud* cumulative_cloud = nullptr;  // PC_cum,t
  const geometry::Cloud* free_cloud = nullptr;        // PC_free,t (may be null / empty)
  // Per point of cumulative_cloud: Tactile-Image features (§9.1, mapping::StepMaps), or null.
  const std::vector<features::Fpfh>* cumulative_features = nullptr;
  // Per point of cumulative_cloud: the pads' normals (mapping::StepMaps::cumulative_normals), or null.
  const std::vector<Eigen::Vector3d>* cumulative_normals = nullptr;
};

struct RegionReport {
  int id = -1;
  RegionStatus status = RegionStatus::new_region;
  int points = 0;
  std::vector<int> merged_from;
  int merged_into = -1;
  bool evolved = false;            // its filter ran this step (New / Modified / Merged)
  ExitDecision exit;               // of the top match (zero when there is none)
  std::vector<PartMatch> matches;  // the filter's state, best first (at most t)
};

struct PartsTimes {
  double regions_ms = 0.0, filters_ms = 0.0, fitting_ms = 0.0, total_ms = 0.0;
};

struct PartsStepOutput {
  int step = 0;
  std::vector<RegionReport> regions;         // alive (ascending id), then Deleted
  std::vector<RegionMatches> fitting_input;  // the alive regions with matches (ObjectHypothesis indexes it)
  std::vector<ObjectHypothesis> objects;     // best first
  std::optional<exploration::ExplorationRequest> request;
  PartsTimes times;
};

// A region's part matches from its filter's state (best first): at most t; with distinct_parts_first
// the best hypothesis of each part first (in state order), then the remaining ones in state order.
[[nodiscard]] std::vector<recognition::Hypothesis> ordered_matches(
    const std::vector<recognition::TrackedHypothesis>& state, int t, bool distinct_parts_first);

class PartsRecognizer {
 public:
  // `parts` must outlive the recogniser.
  PartsRecognizer(const PartDatabase& parts, const PartsParams& params, std::uint64_t seed);
  [[nodiscard]] PartsStepOutput step(const PartsStepInput& input, const std::atomic<bool>* cancel = nullptr);
  [[nodiscard]] const PartsParams& params() const { return params_; }

 private:
  const PartDatabase& parts_;
  PartsParams params_;
  std::uint64_t seed_;
  RegionTracker tracker_;
  std::map<int, RegionFilter> filters_;
};

}  // namespace haptoscope::parts
