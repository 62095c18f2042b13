#pragma once
// One step of recognition by parts as the engine publishes and stores it (issue 4 §2, issue 6): the
// PartsRecognizer's output — regions with their ids, statuses, point counts, merges, exit strategy and
// the filter's part matches (part, T_world_part, Eq 5.1 weight), the part-fitting object hypotheses
// with their parts and Eq 9.3 errors, the request to the explorer, the stage times — plus the names of
// the parts and objects it refers to, and (not stored: rebuilt from the session and the maps) the
// cumulative edges and the regions' points the viewer draws.
//
// Stored as the "detail" object of the step's row in the session's results table
// (session::StoredStep::detail_json), format kPartsStepFormat; a stored step of another format, or a
// missing, mistyped or inconsistent field, is an error naming the field (the engine then recomputes).
// Non-finite numbers are written as the strings "inf", "-inf", "nan" and read back exactly.

#include <map>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/engine/engine.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/parts/parts_recognizer.hpp"

namespace haptoscope::parts {

inline constexpr const char* kPartsStepFormat = "haptoscope.results.parts_step.v1";

// What a stored step names a part by (a part index alone would be misread against another part set).
struct PartLabel {
  std::string name;    // "object#k"
  std::string object;  // its object's name
  int part_index = 0;  // k
  bool operator==(const PartLabel&) const = default;
};

struct PartsRegionView {
  int id = -1;
  geometry::Cloud points;  // the region's segmented input cloud (world)
};

struct PartsStepView final : engine::StepDetail {
  int step = 0;
  // regions (matches: the filter's state, best first, at most t), fitting_input (the alive regions
  // with matches, rebuilt from the regions when read back), objects, request, times.
  PartsStepOutput out;
  double edges_ms = 0.0;                  // this step's Tactile-Image edges (not in out.times)
  std::vector<std::string> object_names;  // per out.objects entry: its object's database name
  std::map<int, PartLabel> part_labels;   // every part index that out names
  // Not stored: the cumulative edges after this step (explored flags rebuilt from the actions) and
  // the alive regions' points, ascending id; filled when the run keeps geometry (the viewer).
  bool has_geometry = false;
  std::vector<mapping::CumulativeEdge> edges;
  std::vector<PartsRegionView> regions;

  [[nodiscard]] const RegionReport* report(int region_id) const;     // alive region, nullptr if absent
  [[nodiscard]] const PartsRegionView* region(int region_id) const;  // nullptr if absent
};

// The stored form (one JSON object as text) and back. parse_parts_step maps the object names to
// `objects` (an unknown name is an error) and rebuilds out.fitting_input; geometry stays empty.
[[nodiscard]] std::string parts_step_json(const PartsStepView& view);
[[nodiscard]] Result<PartsStepView> parse_parts_step(const std::string& text,
                                                     const database::Database& objects);

// The fitting input part fitting saw: the alive regions with matches, in order (as PartsRecognizer).
[[nodiscard]] std::vector<RegionMatches> fitting_input_of(const std::vector<RegionReport>& regions);

}  // namespace haptoscope::parts
