#pragma once
// Runs many sessions through the engine for `haptoscope eval`: checks them first (readable, with
// ground truth whose object is in the database; every offender named), then runs them with `jobs`
// workers, one engine each, all sharing the one loaded database read-only. Each run's results are
// stored in its session (or served from the session's results cache, as `haptoscope run` does).
// Like `run`, the sessions are seen through their annotations (docs/annotations.md: invalid steps,
// masks, annotated ground truth; the annotation hash is part of the results cache key).
//
// Sharing the database: Database is immutable after load_database (plain vectors, k-d trees and the
// feature index without mutable state; FeatureIndex::nearest keeps its scratch thread_local), and the
// recognisers only read it, so concurrent engines over one `const Database&` are safe.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/engine/engine.hpp"
#include "core/eval/aggregate.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::eval {

struct CheckedSession {
  std::string path;
  session::SessionMetadata metadata;
  std::string object;  // ground-truth object (annotated or recorded)
  std::size_t steps = 0;
};

// Every path readable as a session whose (annotated) ground truth names an object of `db`; the error
// lists all offenders (missing / unreadable files, sessions without ground truth, objects not in the
// database).
[[nodiscard]] Result<std::vector<CheckedSession>> check_sessions(const std::vector<std::string>& paths,
                                                                 const database::Database& db);

// The method: `requested`, else the sessions' default (bricpsf; bricpsf-movable for movable
// sessions). Sessions with different defaults need an explicit method (error).
[[nodiscard]] Result<recognition::Method> resolve_method(const std::vector<CheckedSession>& sessions,
                                                         std::optional<recognition::Method> requested);

struct SessionOutcome {
  RunRecord record;
  bool from_cache = false;  // served from the session's results table
  bool stored = false;      // results written to the session
  std::string store_error, cache_error;
  double seconds = 0.0;  // wall time of this session (read + run)
};

// Called once per finished session, serialised (never concurrently): its 0-based index in `paths`.
using OutcomeFn = std::function<void(std::size_t index, const SessionOutcome& outcome)>;

// A method that needs more than the engine's defaults (recognition by parts, parts_eval.hpp). Called
// on the worker that runs the session, concurrently for different sessions.
struct MethodHooks {
  // Before Engine::start: sets up `eng` for `session` (recognizer factory) and returns the run's
  // extension (RunOptions::extension; it must not outlive `session`).
  std::function<Result<std::shared_ptr<engine::MethodExtension>>(const session::Session& session,
                                                                 engine::Engine& eng)>
      prepare;
  // After a finished run: adds the method's own metrics to `record` (one RunStep per step already).
  std::function<Status(const session::Session& session, const engine::Engine& eng, RunRecord& record)> finish;
};

// Runs `paths` (already checked) with `jobs` >= 1 workers. Outcomes in the order of `paths`. On a
// failure no new session starts and the error of the first failed session (in list order) is
// returned, naming it.
[[nodiscard]] Result<std::vector<SessionOutcome>> run_sessions(const std::vector<std::string>& paths,
                                                               const database::Database& db,
                                                               recognition::Method method,
                                                               const recognition::RecognitionParams& params,
                                                               int jobs, const OutcomeFn& on_done = {},
                                                               const MethodHooks& hooks = {});

}  // namespace haptoscope::eval
