#pragma once
// The viewer's documents and selection, owned by the GUI thread (DESIGN.md "Threads"): the open
// session and database, the engine that runs the recognition in its worker, the current step and the
// selected hypothesis. poll() reads the engine's published snapshots without waiting; panels read
// the model and never modify the engine directly (they call the model's actions).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/annotation/annotation_staleness.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/engine/engine.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_types.hpp"
#include "widgets/parts_run.hpp"
#include "widgets/viewer_log.hpp"

namespace haptoscope::widgets {

class ViewerModel {
 public:
  ViewerModel();
  ~ViewerModel();  // cancels the engine before the session and database go
  ViewerModel(const ViewerModel&) = delete;
  ViewerModel& operator=(const ViewerModel&) = delete;

  // Actions (GUI thread). A failure is returned and logged; the previous document stays open.
  Status open_session(const std::string& path);
  Status open_database(const std::string& path);
  // Cancels a running run and starts the engine with the current method and parameters (a stored
  // run for that key is served from the session's results cache). Needs a session and a database.
  Status restart_engine();
  void cancel_engine();
  // Method and parameters for the next start, without starting (headless rendering before opening).
  // An explicit method is kept when a session opens (otherwise the session's default is taken).
  // nullopt: the session's default method (bricpsf, bricpsf-movable for movable sessions).
  void configure(std::optional<recognition::Method> method, const recognition::RecognitionParams& params);
  void set_params(const recognition::RecognitionParams& params);  // restarts when ready
  void set_method(recognition::Method method);                    // restarts when ready
  void set_step(int step);                                        // clamped to the session's steps
  // The engine worker's nice value from the second published step of each run on (the GLFW viewer
  // passes engine::kWorkerNice so frames keep their core; -1, the default, leaves it unchanged). The
  // first step of a run, the one the user waits for after opening a session or changing a parameter,
  // is computed at the GUI's priority; the worker lowers its own priority once it is published (from
  // the engine's progress callback, on the worker; the threads it starts later inherit it).
  void set_worker_nice(int nice) { worker_nice_.store(nice); }
  // Called on the engine's worker after each published step (the GLFW viewer posts an empty event
  // there, so its loop draws the step at once instead of at its next timeout). Set it before the first
  // session opens; it must be thread-safe.
  void set_on_publish(std::function<void()> on_publish) { on_publish_ = std::move(on_publish); }
  void select_hypothesis(std::int64_t id);  // -1: none

  // Once per frame: takes the engine's newest state (never blocks on the worker).
  void poll();

  // Read-only state for the panels.
  [[nodiscard]] const session::Session* session() const { return session_.get(); }
  [[nodiscard]] const database::Database* database() const { return database_.get(); }
  [[nodiscard]] const std::string& session_path() const { return session_path_; }
  [[nodiscard]] const std::string& database_path() const { return database_path_; }
  [[nodiscard]] int steps() const;  // steps of the session (0 without one)
  [[nodiscard]] int step() const { return step_; }
  [[nodiscard]] std::int64_t selected_id() const { return selected_id_; }
  [[nodiscard]] recognition::Method method() const { return method_; }
  [[nodiscard]] const recognition::RecognitionParams& params() const { return params_; }
  // The snapshot of the current step; nullptr while it is not published yet.
  [[nodiscard]] const std::shared_ptr<const engine::StepResult>& current() const { return current_; }
  // Snapshot of any step (nullptr if not published). Cheap: a mutex-guarded vector read.
  [[nodiscard]] std::shared_ptr<const engine::StepResult> snapshot(int step) const;
  [[nodiscard]] int published() const { return published_; }
  [[nodiscard]] const engine::RunSummary& run_summary() const { return summary_; }
  [[nodiscard]] bool engine_running() const { return summary_.state == engine::RunState::running; }
  // The selected hypothesis in the current snapshot (nullptr if none or not in the top list).
  [[nodiscard]] const recognition::TrackedHypothesis* selected_hypothesis() const;
  [[nodiscard]] int selected_rank() const;  // 0-based rank of the selection in current(), -1 if absent
  // Recognition by parts (method parts): per step the regions, part matches, edges (parts_run.hpp).
  [[nodiscard]] const PartsRun& parts_run() const { return *parts_run_; }
  [[nodiscard]] ViewerLog& log() { return log_; }
  [[nodiscard]] const ViewerLog& log() const { return log_; }

  // Annotations (issue 7, docs/annotations.md "In the viewer"): the session's annotation layer, opened with
  // the session; read-only (annotations()->read_only_reason()) when another editor has it. Every edit, undo
  // and redo is one transaction in the session file. The engine runs on the annotated session (invalid steps
  // skipped, masked sensels ignored); after an edit of validity or masks, results_stale() says the shown
  // results no longer match until restart_engine(). Ground truth: ground_truth() and metrics() below.
  [[nodiscard]] const annotation::AnnotationStore* annotations() const { return annotations_.get(); }
  Status edit_annotations(annotation::Edit edit);
  Status undo_annotation();
  Status redo_annotation();
  [[nodiscard]] bool results_stale() const { return results_staleness().any(); }
  // What the shown run no longer matches: steps whose validity changed, masks (ground-truth edits
  // never make it stale: metrics() and everything drawn from ground_truth() follow them at once).
  [[nodiscard]] annotation::Staleness results_staleness() const;
  // Re-reads the annotations from the file (a read-only model following another editor, e.g. A/B's B).
  Status reload_annotations();

  // The ground truth the viewer shows and measures against: the annotated object and poses over the
  // recorded ones (annotation::effective_ground_truth), current after every edit, undo and redo
  // (without re-running); nullptr when the session has none.
  [[nodiscard]] const session::GroundTruth* ground_truth() const {
    return ground_truth_ ? &*ground_truth_ : nullptr;
  }
  // Changes whenever ground_truth() may have changed (a key for caches of what is drawn from it).
  [[nodiscard]] std::uint64_t ground_truth_revision() const { return ground_truth_revision_; }
  // The metrics (rank of the true object, pose errors; METHOD.md §11) of step `step`'s snapshot
  // against ground_truth(): the engine's own when the run measured against the same truth at that
  // step, else recomputed here (cached per snapshot and revision). nullopt while the step is not
  // published or without ground truth.
  [[nodiscard]] std::optional<engine::GroundTruthMetrics> metrics(int step) const;

  // Blocks until step `step` is published or the run ends (headless rendering only, never in the GUI).
  bool wait_for_step(int step);
  void wait_for_run();  // blocks until the engine's run ends (headless only)

 private:
  std::unique_ptr<session::Session> session_;
  std::unique_ptr<database::Database> database_;
  std::string session_path_, database_path_;
  std::unique_ptr<annotation::AnnotationStore> annotations_;
  session::Session run_session_;             // the annotated session the engine runs on (outlives the run)
  annotation::Annotations run_annotations_;  // what the running results honour
  std::optional<session::GroundTruth> ground_truth_;  // effective: annotations over the recording
  std::uint64_t ground_truth_revision_ = 0;
  struct CachedMetrics {
    std::shared_ptr<const engine::StepResult> snapshot;
    std::uint64_t revision = 0;
    std::optional<engine::GroundTruthMetrics> metrics;
  };
  mutable std::vector<CachedMetrics> metrics_cache_;                    // per step
  std::unique_ptr<PartsRun> parts_run_ = std::make_unique<PartsRun>();  // the engine's parts recogniser
  engine::Engine engine_;  // declared after the documents: destroyed (joined) first
  recognition::Method method_ = recognition::Method::bricpsf;
  bool method_explicit_ = false;
  recognition::RecognitionParams params_;
  int step_ = 0;
  std::int64_t selected_id_ = -1;
  std::atomic<int> worker_nice_{-1};
  std::atomic<bool> priority_failed_{false};  // the worker could not lower its priority (logged by poll)
  std::function<void()> on_publish_;
  void on_worker_publish();  // the engine's progress callback (worker thread)
  std::shared_ptr<const engine::StepResult> current_;
  int published_ = 0;
  engine::RunSummary summary_;
  engine::RunState last_state_ = engine::RunState::idle;
  ViewerLog log_;
  void refresh_ground_truth();  // after the session or its annotations changed
};

}  // namespace haptoscope::widgets
