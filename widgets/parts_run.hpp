#pragma once
// Recognition by parts in the viewer (issue 6, docs/parts.md "In the viewer"): the engine runs
// Method::parts through a recogniser adapter made here (Engine::set_recognizer_factory). Per step the
// adapter detects the step's Tactile-Image edges into the cumulative edges (as parts::run_parts_session
// does for `haptoscope run --method parts`), runs one parts::PartsRecognizer step on the engine's PC_cum /
// PC_free, hands the engine the part-fitting object hypotheses (ranked, origin part_fitting) and keeps
// what the panels draw in a PartsStepView: the regions with their points and part matches, the
// cumulative edges with explored flags, the request. Views are published before the engine's snapshot
// of the same step, so a panel that sees snapshot k finds view k.
//
// Explored flags: the follower's flags are not recorded; they are rebuilt from the actions: a step whose
// action is "follow-edge...;edge=E" followed the unexplored end point of E closest to the last touching
// pad (the previous valid step's sensor position), which is marked explored before the step's edges join.
//
// The part database is loaded once per database file (on the engine's worker: 67 parts take seconds).
// Parts runs are not stored in the session's results cache (the views are not part of the stored run).

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/parts_recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::widgets {

struct PartsRegionView {
  int id = -1;
  geometry::Cloud points;  // the region's segmented input cloud (world)
};

struct PartsStepView {
  int step = 0;
  parts::PartsStepOutput out;                  // regions, matches, object hypotheses, request, times
  std::vector<mapping::CumulativeEdge> edges;  // cumulative edges after this step (explored flags rebuilt)
  std::vector<PartsRegionView> regions;        // alive regions with matches or not, ascending id
  [[nodiscard]] const parts::RegionReport* report(int region_id) const;  // nullptr if absent
  [[nodiscard]] const PartsRegionView* region(int region_id) const;      // nullptr if absent
};

class PartsRun {
 public:
  // For Engine::set_recognizer_factory: Method::parts -> the parts adapter over the session given to
  // prepare(), every other method -> recognition::make_recognizer. Returns nullptr (the engine fails the
  // run) when the part database cannot be loaded; error() then says why.
  [[nodiscard]] engine::Engine::RecognizerFactory factory();

  // Before each engine start (GUI thread, no run active): the session the run reads (must outlive it),
  // the database file the parts are loaded from; clears the published views and the error.
  void prepare(const session::Session* session, const std::string& database_path);

  [[nodiscard]] std::shared_ptr<const PartsStepView> at(int step) const;           // nullptr if not published
  [[nodiscard]] std::shared_ptr<const parts::PartDatabase> part_database() const;  // nullptr until loaded
  [[nodiscard]] std::string error() const;  // why the last parts run could not start ("" when it did)

  // The parts adapter itself (tests, benches): `views` receives one view per step.
  using Publish = std::function<void(std::shared_ptr<const PartsStepView>)>;
  [[nodiscard]] static std::unique_ptr<recognition::Recognizer> make_recognizer(
      const session::Session& session, std::shared_ptr<const parts::PartDatabase> parts,
      const recognition::RecognitionParams& filter, std::uint64_t seed, Publish publish);

 private:
  mutable std::mutex mutex_;
  const session::Session* session_ = nullptr;
  std::string database_path_;
  std::string loaded_path_, loaded_hash_;  // what parts_ was loaded from
  std::shared_ptr<const parts::PartDatabase> parts_;
  std::vector<std::shared_ptr<const PartsStepView>> views_;
  std::string error_;
};

// The end point of `edge` that a follow step aimed at: the unexplored one closest to `sensor_position`
// (EdgeFollower::closest_unexplored's choice); -1 when it has none.
[[nodiscard]] int followed_end_point(const mapping::CumulativeEdge& edge,
                                     const Eigen::Vector3d& sensor_position);

// The edge id of a "follow-edge...;edge=E" action, -1 for any other action.
[[nodiscard]] int followed_edge_of(const std::string& action);

}  // namespace haptoscope::widgets
