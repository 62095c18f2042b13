#pragma once
// Recognition by parts in the viewer (issue 6, docs/parts_viewer.md): the engine runs Method::parts
// like any method, through one parts::PartsEngineRun per start (core/parts/parts_engine.hpp): its
// recogniser (Engine::set_recognizer_factory, delegated here to the current run) computes the steps,
// its engine::MethodExtension stores them in the session's results table (method "parts", the parts
// params hash) and serves a stored run on a re-open without recomputing, rebuilding the cumulative
// edges and the regions' points from the session and PC_cum. Every step's PartsStepView (regions
// with their points and part matches, cumulative edges with explored flags, object hypotheses, the
// request) is published here before the engine's snapshot of the same step, so a panel that sees
// snapshot k finds view k.
//
// The part database is loaded once per database file (on the engine's worker: 67 parts take ~1.5 s),
// also for a stored run (the panels draw the parts).

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/parts_engine.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::widgets {

using PartsStepView = parts::PartsStepView;
using PartsRegionView = parts::PartsRegionView;

class PartsRun {
 public:
  // For Engine::set_recognizer_factory: Method::parts -> the current run's parts recogniser, every
  // other method -> recognition::make_recognizer. Returns nullptr (the engine fails the run) when the
  // part database cannot be loaded; error() then says why.
  [[nodiscard]] engine::Engine::RecognizerFactory factory();

  // Before each engine start of a parts run (GUI thread, no run active): the session the run reads
  // (must outlive it), the database file the parts are loaded from and the region filters'
  // parameters; clears the published views and the error. The returned extension goes into
  // RunOptions::extension; nullptr (error() says why) when the database has no parts.
  [[nodiscard]] std::shared_ptr<engine::MethodExtension> prepare(
      const session::Session* session, const std::string& database_path,
      const recognition::RecognitionParams& filter);
  // Before a start of another method: clears the views and the error, drops the current run.
  void clear();

  [[nodiscard]] std::shared_ptr<const PartsStepView> at(int step) const;           // nullptr if not published
  [[nodiscard]] std::shared_ptr<const parts::PartDatabase> part_database() const;  // nullptr until loaded
  [[nodiscard]] std::string error() const;  // why the last parts run could not start ("" when it did)

 private:
  Result<std::shared_ptr<const parts::PartDatabase>> load(const database::Database& db);
  mutable std::mutex mutex_;
  std::shared_ptr<parts::PartsEngineRun> run_;
  std::string database_path_;
  std::string loaded_path_, loaded_hash_;  // what parts_ was loaded from
  std::shared_ptr<const parts::PartDatabase> parts_;
  std::vector<std::shared_ptr<const PartsStepView>> views_;
  std::string error_;
};

// Kept for the panels and tests that name them here (core/parts/parts_engine.hpp).
using parts::followed_edge_of;
using parts::followed_end_point;

}  // namespace haptoscope::widgets
