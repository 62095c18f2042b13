#include "widgets/viewer_model.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/annotation/annotated_session.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::widgets {

ViewerModel::ViewerModel() {
  engine_.set_recognizer_factory(parts_run_->factory());
  engine_.set_progress([this](int, int) { on_worker_publish(); });
}

void ViewerModel::on_worker_publish() {
  if (on_publish_) on_publish_();  // still at the priority the step was computed at
  const int nice = worker_nice_.load();
  if (nice >= 0 && engine::current_thread_nice() < nice)  // after the run's first step (header)
    if (!engine::set_current_thread_nice(nice)) priority_failed_.store(true);
}

ViewerModel::~ViewerModel() {
  engine_.cancel();
  engine_.wait();
}

int ViewerModel::steps() const { return session_ ? static_cast<int>(session_->steps.size()) : 0; }

Status ViewerModel::open_session(const std::string& path) {
  auto read = session::read_session(path);
  if (!read) {
    log_.error("cannot open session: " + read.error().message);
    return read.error();
  }
  engine_.cancel();
  engine_.wait();        // the run refers to the old session
  annotations_.reset();  // releases this model's lock on the previous (or the same) file first
  session_ = std::make_unique<session::Session>(std::move(*read));
  session_path_ = path;
  if (auto store = annotation::AnnotationStore::open(*session_); store) {
    annotations_ = std::move(*store);
    if (annotations_->read_only()) log_.warning("annotations read-only: " + annotations_->read_only_reason());
  } else {
    log_.error("annotations not available: " + store.error().message);
  }
  refresh_ground_truth();
  if (!method_explicit_) method_ = engine::default_method(session_->metadata);
  step_ = 0;
  selected_id_ = -1;
  current_.reset();
  published_ = 0;
  summary_ = {};
  log_.info("opened session " + path + " (" + std::to_string(session_->steps.size()) + " steps)");
  if (database_) return restart_engine();
  log_.info("open a database (File > Open database, --db) to run the recognition");
  return ok_status();
}

Status ViewerModel::open_database(const std::string& path) {
  auto loaded = database::load_database(path);
  if (!loaded) {
    log_.error("cannot open database: " + loaded.error().message);
    return loaded.error();
  }
  engine_.cancel();
  engine_.wait();
  database_ = std::make_unique<database::Database>(std::move(*loaded));
  database_path_ = path;
  log_.info("opened database " + path + " (" + std::to_string(database_->objects.size()) + " objects)");
  if (session_) return restart_engine();
  return ok_status();
}

Status ViewerModel::restart_engine() {
  if (!session_ || !database_) return Error{"restart: open a session and a database first"};
  current_.reset();
  published_ = 0;
  engine_.cancel();
  engine_.wait();  // the old run reads run_session_
  run_annotations_ = annotations_ ? annotations_->annotations() : annotation::default_annotations();
  run_session_ = annotation::annotated_session(*session_, run_annotations_);
  engine::RunOptions options;
  options.annotation_hash = annotation::results_hash(*session_, run_annotations_);
  // options.worker_nice stays -1: the first step runs at the GUI's priority, then the worker lowers its
  // own to worker_nice_ (on_worker_publish).
  if (method_ == recognition::Method::parts) {  // stored and served like any method (parts_run.hpp)
    options.extension = parts_run_->prepare(&run_session_, database_path_, params_);
    if (!options.extension) {
      log_.error("recognition by parts not started: " + parts_run_->error());
      return Error{parts_run_->error()};
    }
  } else {
    parts_run_->clear();
  }
  Status started = engine_.start(run_session_, *database_, method_, params_, std::nullopt, options);
  summary_ = engine_.summary();
  last_state_ = summary_.state;
  if (!started) {
    log_.error("recognition not started: " + started.error().message);
    return started;
  }
  log_.info(std::string("recognition started: ") + recognition::to_string(method_) + ", params hash " +
            summary_.params_hash);  // the effective parameters' (session_params.hpp)
  return ok_status();
}

void ViewerModel::cancel_engine() {
  if (!engine_.running()) return;
  engine_.cancel();
  log_.info("recognition cancelled");
}

void ViewerModel::configure(std::optional<recognition::Method> method,
                            const recognition::RecognitionParams& params) {
  if (method) method_ = *method;
  method_explicit_ = method.has_value();
  params_ = params;
}

void ViewerModel::set_params(const recognition::RecognitionParams& params) {
  if (Status valid = recognition::validate(params); !valid) {
    log_.error(valid.error().message);
    return;
  }
  params_ = params;
  if (session_ && database_) (void)restart_engine();
}

void ViewerModel::set_method(recognition::Method method) {
  // The region filters have their own defaults (docs/parts.md): switch between the two default sets.
  const std::string hash = recognition::params_hash(params_);
  const bool to_parts = method == recognition::Method::parts,
             from_parts = method_ == recognition::Method::parts;
  if (to_parts && !from_parts && hash == recognition::params_hash(recognition::RecognitionParams{}))
    params_ = parts::PartsParams{}.filter;
  else if (from_parts && !to_parts && hash == recognition::params_hash(parts::PartsParams{}.filter))
    params_ = recognition::RecognitionParams{};
  method_ = method;
  method_explicit_ = true;
  if (session_ && database_) (void)restart_engine();
}

void ViewerModel::set_step(int step) {
  step_ = std::clamp(step, 0, std::max(0, steps() - 1));
  current_ = engine_.at(step_);
}

void ViewerModel::select_hypothesis(std::int64_t id) { selected_id_ = id; }

std::shared_ptr<const engine::StepResult> ViewerModel::snapshot(int step) const { return engine_.at(step); }

void ViewerModel::poll() {
  if (priority_failed_.exchange(false))
    log_.warning("the recognition worker could not lower its priority (nice " +
                 std::to_string(worker_nice_.load()) + "): frames may slow down while it runs");
  published_ = engine_.published();
  if (!current_ || current_->step != step_) current_ = engine_.at(step_);
  summary_ = engine_.summary();
  if (summary_.state != last_state_) {
    last_state_ = summary_.state;
    switch (summary_.state) {
      case engine::RunState::finished:
        log_.info(std::string("recognition finished") +
                  (summary_.from_cache ? " (from the results cache)" : "") + ": " +
                  std::to_string(summary_.published) + " steps");
        if (!summary_.cache_error.empty()) log_.warning("stored results not used: " + summary_.cache_error);
        if (!summary_.from_cache && !summary_.stored && !summary_.store_error.empty())
          log_.warning("results not stored: " + summary_.store_error);
        break;
      case engine::RunState::failed:
        log_.error("recognition failed: " + summary_.error);
        if (!parts_run_->error().empty()) log_.error("recognition by parts: " + parts_run_->error());
        break;
      default:
        break;
    }
  }
}

const recognition::TrackedHypothesis* ViewerModel::selected_hypothesis() const {
  const int rank = selected_rank();
  return rank < 0 ? nullptr : &current_->hypotheses[static_cast<std::size_t>(rank)];
}

int ViewerModel::selected_rank() const {
  if (!current_ || selected_id_ < 0) return -1;
  for (std::size_t i = 0; i < current_->hypotheses.size(); ++i)
    if (current_->hypotheses[i].hypothesis.id == selected_id_) return static_cast<int>(i);
  return -1;
}

Status ViewerModel::edit_annotations(annotation::Edit edit) {
  if (!annotations_) return Error{"annotate: no session open"};
  const std::string what = edit.description;
  Status s = annotations_->apply(std::move(edit));
  if (!s)
    log_.error("annotation not saved: " + s.error().message);
  else
    log_.info("annotated: " + what);
  refresh_ground_truth();
  return s;
}

Status ViewerModel::undo_annotation() {
  if (!annotations_) return Error{"undo: no session open"};
  const std::string what = annotations_->undo_description().value_or("");
  Status s = annotations_->undo();
  if (!s)
    log_.error("undo: " + s.error().message);
  else
    log_.info("undone: " + what);
  refresh_ground_truth();
  return s;
}

Status ViewerModel::redo_annotation() {
  if (!annotations_) return Error{"redo: no session open"};
  const std::string what = annotations_->redo_description().value_or("");
  Status s = annotations_->redo();
  if (!s)
    log_.error("redo: " + s.error().message);
  else
    log_.info("redone: " + what);
  refresh_ground_truth();
  return s;
}

annotation::Staleness ViewerModel::results_staleness() const {
  if (!session_ || !annotations_ || summary_.state == engine::RunState::idle) return {};
  annotation::Staleness s = annotation::staleness(*session_, run_annotations_, annotations_->annotations());
  s.ground_truth_steps.clear();  // metrics() follows ground-truth edits without a re-run
  s.ground_truth_object = false;
  return s;
}

Status ViewerModel::reload_annotations() {
  if (!annotations_) return Error{"reload: no session open"};
  Status s = annotations_->reload();
  if (!s) log_.error("annotations not reloaded: " + s.error().message);
  refresh_ground_truth();
  return s;
}

void ViewerModel::refresh_ground_truth() {
  ++ground_truth_revision_;
  if (!session_) {
    ground_truth_.reset();
    return;
  }
  ground_truth_ = annotations_ ? annotation::effective_ground_truth(*session_, annotations_->annotations())
                  : session_->has_ground_truth ? std::optional(session_->ground_truth)
                                               : std::nullopt;
}

std::optional<engine::GroundTruthMetrics> ViewerModel::metrics(int step) const {
  const auto snap = snapshot(step);
  if (!snap || !ground_truth_ || step < 0) return std::nullopt;
  const auto k = static_cast<std::size_t>(step);
  if (k >= ground_truth_->T_world_object.size()) return std::nullopt;
  const session::GroundTruth& ran = run_session_.ground_truth;  // what the engine measured against
  if (snap->metrics && run_session_.has_ground_truth && ran.object == ground_truth_->object &&
      k < ran.T_world_object.size() &&
      ran.T_world_object[k].matrix() == ground_truth_->T_world_object[k].matrix())
    return snap->metrics;
  if (!database_) return std::nullopt;
  if (metrics_cache_.size() <= k) metrics_cache_.resize(k + 1);
  CachedMetrics& c = metrics_cache_[k];
  if (c.snapshot == snap && c.revision == ground_truth_revision_) return c.metrics;
  const auto truth = database_->find(ground_truth_->object);
  const geometry::Cloud none;
  c.snapshot = snap;
  c.revision = ground_truth_revision_;
  c.metrics = engine::step_metrics(snap->hypotheses, truth ? static_cast<int>(*truth) : -1,
                                   truth ? database_->objects[*truth].model.fine_points : none,
                                   ground_truth_->T_world_object[k],
                                   truth ? &database_->objects[*truth].fine_tree : nullptr);
  return c.metrics;
}

bool ViewerModel::wait_for_step(int step) {
  while (!engine_.at(step)) {
    if (!engine_.running()) {
      poll();
      return engine_.at(step) != nullptr;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  poll();
  return true;
}

void ViewerModel::wait_for_run() {
  engine_.wait();
  poll();
}

}  // namespace haptoscope::widgets
