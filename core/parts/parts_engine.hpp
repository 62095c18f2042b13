#pragma once
// Recognition by parts through engine::Engine (issue 4 §2, issue 6): one PartsEngineRun per engine
// start gives the engine
// - the recogniser (factory()): per step the session's Tactile-Image edges into the cumulative edges
//   (sensor::detect_edges -> edges_to_world -> mapping::CumulativeEdges, as the edge follower built
//   them while recording), then one PartsRecognizer step on the engine's PC_cum / PC_free / pad
//   normals / Tactile-Image features; the part-fitting object hypotheses go to the engine ranked
//   (origin part-fitting, id = rank: they are not tracked over steps);
// - the storage (engine::MethodExtension): the run's key is method "parts" + parts_params_hash (every
//   PartsParams field and the database's part set) + revision r<N>+parts.p<M>; each stored step
//   carries the PartsStepView (parts_step_record.hpp) as its detail. A stored run is served without
//   loading the part database or running a filter; with maps (the viewer) the cumulative edges and the
//   regions' points are rebuilt from the session and PC_cum (cheap: no recognition).
//
// Explored flags: the follower's flags are not recorded; they are rebuilt from the actions: a step whose
// action is "follow-edge...;edge=E" followed the unexplored end point of E closest to the last touching
// pad (the previous valid step's sensor position), which is marked explored before the step's edges join.
// With geometry (the viewer) a stored run also loads the part database (the panels draw the parts).

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/engine/engine.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/parts_step_record.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::parts {

// The cumulative edges of a session rebuilt step by step, with the explored flags from the actions.
class SessionEdgeReplay {
 public:
  // max_rise: RegionParams::edge_max_rise (contact peripheries are dropped, sensor/edge_periphery.hpp).
  SessionEdgeReplay(const session::Session& session, double contact_threshold, double max_rise);
  // Adds step `step`'s edges (steps in order, each once); returns the time it took (ms).
  double advance(int step);
  [[nodiscard]] const mapping::CumulativeEdges& edges() const { return edges_; }

 private:
  void mark_followed(const session::Step& step);
  const session::Session& session_;
  mapping::CumulativeEdges edges_;
  sensor::EdgeDetectionParams detection_;
  sensor::SensorModelParams model_;
  double max_rise_ = 1.0;
  std::optional<Eigen::Vector3d> last_sensor_;  // the last touching step's sensor position
};

class PartsEngineRun final : public engine::MethodExtension {
 public:
  // Loads (or hands out a loaded) part database of the object database; called on the worker only
  // when the run is computed.
  using Loader = std::function<Result<std::shared_ptr<const PartDatabase>>(const database::Database&)>;
  // Receives every step's view before the engine publishes that step's snapshot (optional).
  using Publish = std::function<void(std::shared_ptr<const PartsStepView>)>;

  // `session` must outlive the run. `part_set`: part_set_identity() of the database file. `params`
  // take the session's recorded edge settings (parts/recording_params.hpp: part_edge_max_rise from
  // the recording unless given explicitly); params() returns what the run uses (and its key hashes).
  // `geometry`: fill PartsStepView's edges and region points (the viewer; the CLI does not need them).
  PartsEngineRun(const session::Session& session, const PartsParams& params, std::string part_set,
                 Loader loader, bool geometry, Publish publish = {});

  // For Engine::set_recognizer_factory: Method::parts -> this run's recogniser (nullptr when the part
  // database cannot be loaded: error() says why), any other method -> recognition::make_recognizer.
  [[nodiscard]] engine::Engine::RecognizerFactory factory();
  [[nodiscard]] std::string error() const;
  [[nodiscard]] std::shared_ptr<const PartDatabase> part_database() const;  // nullptr until loaded
  [[nodiscard]] const PartsParams& params() const { return params_; }

  // engine::MethodExtension
  [[nodiscard]] std::string params_json() const override;
  [[nodiscard]] std::string params_hash() const override;
  [[nodiscard]] std::string revision() const override;
  [[nodiscard]] std::shared_ptr<const engine::StepDetail> take_detail(int step) override;
  [[nodiscard]] std::string encode(const engine::StepDetail& detail) const override;
  [[nodiscard]] Result<std::shared_ptr<const engine::StepDetail>> decode(
      int step, const std::string& json, const database::Database& db) const override;
  [[nodiscard]] std::shared_ptr<const engine::StepDetail> restore(
      const engine::StepResult& result, std::shared_ptr<const engine::StepDetail> decoded) override;

  // The recogniser's per-step hand-over (used by the recogniser made in factory()).
  void computed(std::shared_ptr<const PartsStepView> view);

 private:
  const session::Session& session_;
  PartsParams params_;
  std::string part_set_;
  Loader loader_;
  bool geometry_;
  Publish publish_;
  std::unique_ptr<SessionEdgeReplay> replay_;            // restore(): edges of a stored run
  mutable const database::Database* objects_ = nullptr;  // decode()'s database, for restore()'s loader
  bool restore_loaded_ = false;                          // restore() asked the loader once
  mutable std::mutex mutex_;                             // guards error_, parts_
  std::string error_;
  std::shared_ptr<const PartDatabase> parts_;
  std::shared_ptr<const PartsStepView> pending_;  // the last computed step, until take_detail
};

// The end point of `edge` that a follow step aimed at: the unexplored one closest to `sensor_position`
// (EdgeFollower::closest_unexplored's choice); -1 when it has none.
[[nodiscard]] int followed_end_point(const mapping::CumulativeEdge& edge,
                                     const Eigen::Vector3d& sensor_position);

// The edge id of a "follow-edge...;edge=E" action, -1 for any other action.
[[nodiscard]] int followed_edge_of(const std::string& action);

// The region points a view shows: for each alive region of `out`, the points of `cloud` within
// region_distance of its cumulative edge (the tracker's segmentation).
[[nodiscard]] std::vector<PartsRegionView> region_views(const PartsStepOutput& out,
                                                        const mapping::CumulativeEdges& edges,
                                                        const geometry::Cloud& cloud,
                                                        const RegionParams& params);

}  // namespace haptoscope::parts
