#pragma once
// The recognition engine (DESIGN.md "Threads", "Data flow"): runs a session's steps through the
// sensor model, fusion, free space and a recognition method in one worker thread and publishes an
// immutable snapshot per step. The CLI and the viewer use it alike.
//
// - Snapshots: std::shared_ptr<const StepResult>, appended under a mutex; latest() and at(step) never
//   block on the worker for longer than a vector push.
// - Cancellation is cooperative: cancel() sets an atomic flag the worker checks per step and the
//   methods check per hypothesis / RANSAC batch. A cancelled run stores nothing.
// - Determinism: same session, database, method, parameters and seed -> identical snapshots (clouds,
//   hypotheses, metrics; not the timings).
// - Cache: results are stored in the session's results table keyed by (method, params_hash). On
//   start, a stored run for the key that covers every step, was made with the same seed and the same
//   database (content hash) is published without running the method (StepResult::from_cache). Its
//   snapshots carry hypotheses (with histories rebuilt from the stored steps), metrics and the stored
//   timings; the clouds are recomputed by the mapper (cheap: no recognition) when RunOptions::maps is
//   set, else left empty. Otherwise the run is computed and stored when it finishes.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/engine/metrics.hpp"
#include "core/engine/session_params.hpp"
#include "core/engine/worker_priority.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/mapping_params.hpp"
#include "core/recognition/mapping_params_for.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::engine {

// Per-stage wall times of one step (ms).
struct StepTimings {
  double mapping_ms = 0.0;  // sensor model + fusion + occupancy + free-space cloud
  double features_ms = 0.0, pruning_ms = 0.0, ransac_ms = 0.0, icp_ms = 0.0, evaluation_ms = 0.0,
         free_space_ms = 0.0;   // the method's stages (recognition::StageTimes)
  double recognition_ms = 0.0;  // the method's whole step
  double total_ms = 0.0;        // mapping + recognition
};

// A method's own per-step results beyond the ranked hypotheses (recognition by parts: regions, part
// matches, part-fitting hypotheses, the request; core/parts/parts_engine.hpp). Immutable once published.
struct StepDetail {
  virtual ~StepDetail() = default;
};

struct StepResult {
  int step = 0;
  int steps = 0;  // steps in the session
  bool valid = true;
  bool from_cache = false;           // published from the results table, the method did not run
  bool has_maps = false;             // the clouds below are filled
  geometry::Cloud cumulative_cloud;  // PC_cum,t (believed world frame)
  std::vector<int> acquired_step;    // per cumulative point: step it was first acquired at
  geometry::Cloud free_space_cloud;  // PC_free,t (Eq 3.4)
  // A k-d tree over cumulative_cloud, built in the worker when the maps are filled (the viewer's
  // residual colours query it instead of building one on the GUI thread); nullptr without maps.
  std::shared_ptr<const geometry::KdTree> contact_tree;
  std::vector<recognition::TrackedHypothesis> hypotheses;  // ranked, best first (ids, histories)
  std::vector<std::string> object_names;                   // database name of each hypothesis's object
  StepTimings times;
  std::optional<GroundTruthMetrics> metrics;  // when the session has ground truth
  std::shared_ptr<const StepDetail> detail;   // RunOptions::extension's per-step results (else nullptr)
};

// A method whose results are more than RecognitionParams and ranked hypotheses (recognition by parts,
// core/parts/parts_engine.hpp), given to one run through RunOptions::extension. The engine stores and
// serves its runs like any method's, keyed by (method, params_hash()) with the revision
// kResultsRevision + "+" + revision(); every stored step carries the extension's detail. Called on the
// engine's worker only.
class MethodExtension {
 public:
  virtual ~MethodExtension() = default;
  // The run's whole parameters (stored as params_json) and their hash (the cache key; replaces
  // recognition::params_hash of the RecognitionParams given to start()).
  [[nodiscard]] virtual std::string params_json() const = 0;
  [[nodiscard]] virtual std::string params_hash() const = 0;
  // The revision of what the method computes beyond the engine's ("parts.p1"): a stored run of
  // another revision is recomputed, never read.
  [[nodiscard]] virtual std::string revision() const = 0;
  // After the recogniser's step `step` of a computed run: that step's detail (nullptr fails the run).
  [[nodiscard]] virtual std::shared_ptr<const StepDetail> take_detail(int step) = 0;
  // The detail serialised for the results table (one JSON object as text).
  [[nodiscard]] virtual std::string encode(const StepDetail& detail) const = 0;
  // A stored step's detail back; every step of a stored run is decoded before any is published, and
  // an error (naming the field) makes the engine recompute the run (RunSummary::cache_error).
  [[nodiscard]] virtual Result<std::shared_ptr<const StepDetail>> decode(
      int step, const std::string& json, const database::Database& db) const = 0;
  // Before a stored step is published, in step order, with its maps filled when RunOptions::maps: the
  // detail to publish (e.g. with geometry rebuilt from the maps). Default: the decoded one.
  [[nodiscard]] virtual std::shared_ptr<const StepDetail> restore(const StepResult& result,
                                                                  std::shared_ptr<const StepDetail> decoded) {
    (void)result;
    return decoded;
  }
};

struct RunOptions {
  bool use_cache = true;  // publish a complete stored run for the key instead of computing
  bool store = true;      // store a finished computed run in the session file
  bool maps = true;       // fill the clouds of every snapshot (also for cached runs)
  // What the session's annotations change in the results (annotation::results_hash: invalid steps,
  // masked sensels; "" for none). Part of the cache key: a stored run with another hash is stale and
  // recomputed. The session passed to start() must already have them applied
  // (annotation::annotated_session).
  std::string annotation_hash;
  // The worker's nice value (worker_priority.hpp), inherited by the threads it starts; -1 leaves
  // the caller's (the CLI, headless renders). The interactive viewer passes kWorkerNice so that its
  // frames keep their core while the engine runs.
  int worker_nice = -1;
  // A method with its own per-step results and parameters (recognition by parts); nullptr for the
  // whole-object methods. Shared with the caller, used by this run only.
  std::shared_ptr<MethodExtension> extension;
};

enum class RunState { idle, running, finished, cancelled, failed };
[[nodiscard]] const char* to_string(RunState state);

struct RunSummary {
  RunState state = RunState::idle;
  std::string method;                     // "bricpsf", ...
  std::string params_hash;                // recognition::params_hash of `params` (or the extension's)
  recognition::RecognitionParams params;  // what the run uses: the requested ones with the session's
                                          // defaults resolved (effective_params, session_params.hpp)
  std::uint64_t seed = 0;
  int steps = 0;             // steps in the session
  int published = 0;         // snapshots published
  int recognizer_steps = 0;  // Recognizer::step calls made (0 when served from cache)
  bool from_cache = false;
  bool stored = false;         // the run was written to the session's results table
  std::string store_error;     // why it was not (read-only file, locked, ...); empty otherwise
  std::string cache_error;     // a stored run that could not be used (corrupt payload, ...)
  std::string error;           // state == failed
  std::string priority_error;  // RunOptions::worker_nice could not be set (the run goes on)
};

// The revision of what the mapping and recognition code computes for given inputs. Stored with every
// run; a stored run of another revision is recomputed (a code change that alters results, such as
// the PC_free sampling of r2, must not be served from an old cache). Bump it with such a change.
// r3: query normals from the pads that touched each point (tactile_normals), the selectable
// patch-border mask. r4: ICP stops on a 0.1 mm point motion (icp_convergence is a length), the movable
// method's d_outlier_movable and its own ICP iteration cap, per-object Batch RANSAC candidate buckets.
// r5: the movable method's MAP motion estimate (sigma_point_movable, motion_icp.hpp). r6: the movable
// method's new hypotheses at most max_fresh_per_object_movable per object (a new parameter: every hash).
// r7: geometric_registrations 25 by default (was 0) and geometric_registrations_movable (0), the bounded
// ICP nearest-point search (same pairs; a new parameter: every hash).
// r8: sigma_eef, static BRICPSF's per-step EEF offsets (off by default; a new parameter: every hash).
// r9: geometric_registrations_movable 25 by default (was 0; docs/accuracy.md "Session 8: movable").
// r10: sigma_eef defaults to "from the session" (-1): static BRICPSF corrects the per-step EEF offsets on
// underwater, deep-sea and corroded sessions (1 cm), not on ground (session_params.hpp).
inline constexpr const char* kResultsRevision = "r10";

// The revision stored with a run: kResultsRevision, "+" the extension's revision when there is one.
[[nodiscard]] std::string results_revision(const MethodExtension* extension);

// RecognitionParams -> the mapper's parameters (core/recognition/mapping_params_for.hpp).
using recognition::mapping_params_for;

// bricpsf, or bricpsf-movable for sessions recorded with a movable object.
[[nodiscard]] recognition::Method default_method(const session::SessionMetadata& metadata);

// Whether the database can serve the session: at least one object, at least one pad used for
// contact, and the database's features computed with the parameters' normal and feature radii
// (descriptors at other radii do not match). The message names the parameter and the valid value.
[[nodiscard]] Status check_compatible(const session::Session& session, const database::Database& db,
                                      const recognition::RecognitionParams& params);

class Engine {
 public:
  using ProgressFn = std::function<void(int step, int steps)>;  // from the worker, after each publish
  using RecognizerFactory = std::function<std::unique_ptr<recognition::Recognizer>(
      recognition::Method, const database::Database&, const recognition::RecognitionParams&, std::uint64_t)>;

  Engine();
  ~Engine();  // cancels and joins
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Set before start(). The factory defaults to recognition::make_recognizer (tests inject fakes).
  void set_progress(ProgressFn progress);
  void set_recognizer_factory(RecognizerFactory factory);

  // Cancels and joins a running run, clears the snapshots, validates the parameters and the
  // compatibility (errors returned, nothing started), then starts the worker. `session` and `db`
  // must outlive the run (until wait() returns or the engine is destroyed). Seed: metadata.seed
  // unless given. The run uses, hashes and stores effective_params(params, method, metadata)
  // (session_params.hpp: sigma_eef < 0 from the session's preset); RunSummary::params holds them.
  // Not from the progress callback (it runs on the worker, which start() joins).
  [[nodiscard]] Status start(const session::Session& session, const database::Database& db,
                             recognition::Method method, const recognition::RecognitionParams& params,
                             std::optional<std::uint64_t> seed = std::nullopt,
                             const RunOptions& options = {});
  void cancel();
  RunSummary wait();  // joins the worker (no-op when none) and returns the summary
  [[nodiscard]] bool running() const;

  [[nodiscard]] std::shared_ptr<const StepResult> latest() const;      // nullptr before the first step
  [[nodiscard]] std::shared_ptr<const StepResult> at(int step) const;  // nullptr if not published
  [[nodiscard]] int published() const;
  [[nodiscard]] RunSummary summary() const;  // a copy, safe while running

 private:
  struct Job;
  void run(const Job& job);
  void publish(std::shared_ptr<const StepResult> result);
  bool serve_from_cache(const Job& job);

  ProgressFn progress_;
  RecognizerFactory factory_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> running_{false};
  mutable std::mutex mutex_;  // guards snapshots_ and summary_
  std::vector<std::shared_ptr<const StepResult>> snapshots_;
  RunSummary summary_;
};

}  // namespace haptoscope::engine
