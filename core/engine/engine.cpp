#include "core/engine/engine.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/session/results_store.hpp"

namespace haptoscope::engine {
namespace {

using recognition::TrackedHypothesis;

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

session::StoredStep to_stored(const StepResult& r) {
  session::StoredStep s;
  s.step = r.step;
  s.valid = r.valid;
  s.time_ms = r.times.total_ms;
  s.stages = {r.times.mapping_ms, r.times.features_ms,   r.times.pruning_ms,   r.times.ransac_ms,
              r.times.icp_ms,     r.times.evaluation_ms, r.times.free_space_ms};
  for (std::size_t i = 0; i < r.hypotheses.size(); ++i) {
    const TrackedHypothesis& t = r.hypotheses[i];
    session::StoredHypothesis h;
    h.rank = static_cast<int>(i) + 1;
    h.id = t.hypothesis.id;
    h.object = r.object_names[i];
    h.weight = t.hypothesis.evaluation.weight;
    h.wt_cont = t.hypothesis.evaluation.wt_cont;
    h.wt_free = t.hypothesis.evaluation.wt_free;
    h.log_weight = t.hypothesis.evaluation.log_weight;
    h.T_world_object = geometry::to_row_major(t.hypothesis.T_world_object);
    h.origin = recognition::to_string(t.hypothesis.origin);
    h.origin_step = t.hypothesis.origin_step;
    const geometry::Pose correction = !t.history.empty() && t.history.back().step == r.step
                                          ? t.history.back().icp_correction
                                          : geometry::Pose::Identity();
    h.icp_correction = geometry::to_row_major(correction);
    s.hypotheses.push_back(h);
  }
  return s;
}

}  // namespace

const char* to_string(RunState state) {
  switch (state) {
    case RunState::idle:
      return "idle";
    case RunState::running:
      return "running";
    case RunState::finished:
      return "finished";
    case RunState::cancelled:
      return "cancelled";
    case RunState::failed:
      return "failed";
  }
  return "unknown";
}

std::string results_revision(const MethodExtension* extension) {
  return extension == nullptr ? std::string(kResultsRevision)
                              : std::string(kResultsRevision) + "+" + extension->revision();
}

recognition::Method default_method(const session::SessionMetadata& metadata) {
  return metadata.movable ? recognition::Method::bricpsf_movable : recognition::Method::bricpsf;
}

Status check_compatible(const session::Session& session, const database::Database& db,
                        const recognition::RecognitionParams& params) {
  const std::string where = session.path.empty() ? std::string("session") : session.path;
  if (db.objects.empty()) return make_error(db.info.path, "", "the database holds no objects");
  bool contact_pad = false;
  for (const session::SensorLayout& s : session.sensors) contact_pad = contact_pad || s.used_for_contact;
  if (!contact_pad)
    return make_error(where, "sensors",
                      "no pad is used for contact (sensors.used_for_contact): the database's contact "
                      "features cannot be matched against this sensor layout");
  const auto& f = db.info.params.features;
  const auto mismatch = [&](const char* name, double ours, double theirs) {
    return make_error(db.info.path, "",
                      std::string("parameter ") + name + " = " + metres(ours) +
                          " m, but the database's features were computed with " + name + " = " +
                          metres(theirs) + " m (valid value: " + metres(theirs) +
                          "; or rebuild the database)");
  };
  if (std::abs(params.feature_radius - f.feature_radius) > 1e-12)
    return mismatch("feature_radius", params.feature_radius, f.feature_radius);
  if (std::abs(params.normal_radius - f.normal_radius) > 1e-12)
    return mismatch("normal_radius", params.normal_radius, f.normal_radius);
  return ok_status();
}

struct Engine::Job {
  const session::Session* session = nullptr;
  const database::Database* db = nullptr;
  recognition::Method method = recognition::Method::bricpsf;
  recognition::RecognitionParams params;
  std::string params_hash;
  std::uint64_t seed = 0;
  RunOptions options;
  int true_object = -1;
};

Engine::Engine() = default;

Engine::~Engine() {
  cancel();
  (void)wait();
}

void Engine::set_progress(ProgressFn progress) { progress_ = std::move(progress); }
void Engine::set_recognizer_factory(RecognizerFactory factory) { factory_ = std::move(factory); }

Status Engine::start(const session::Session& session, const database::Database& db,
                     recognition::Method method, const recognition::RecognitionParams& params,
                     std::optional<std::uint64_t> seed, const RunOptions& options) {
  cancel();
  (void)wait();
  if (Status s = recognition::validate(params); !s) return s;
  // What the run uses, hashes and reports: the session-dependent defaults resolved (session_params.hpp).
  const recognition::RecognitionParams effective = effective_params(params, method, session.metadata);
  if (Status s = check_compatible(session, db, effective); !s) return s;
  if (options.worker_nice < -1 || options.worker_nice > 19)
    return make_error("", "worker_nice",
                      std::to_string(options.worker_nice) + " is outside -1 (unchanged) .. 19");

  Job job;
  job.session = &session;
  job.db = &db;
  job.method = method;
  job.params = effective;
  job.params_hash =
      options.extension ? options.extension->params_hash() : recognition::params_hash(effective);
  job.seed = seed.value_or(session.metadata.seed);
  job.options = options;
  if (session.has_ground_truth)
    if (auto idx = db.find(session.ground_truth.object)) job.true_object = static_cast<int>(*idx);

  {
    std::lock_guard lock(mutex_);
    snapshots_.clear();
    summary_ = RunSummary{};
    summary_.state = RunState::running;
    summary_.method = recognition::to_string(method);
    summary_.params_hash = job.params_hash;
    summary_.params = job.params;
    summary_.seed = job.seed;
    summary_.steps = static_cast<int>(session.steps.size());
  }
  cancel_.store(false);
  running_.store(true);
  worker_ = std::thread([this, job = std::move(job)] {
    if (job.options.worker_nice >= 0)
      if (Status s = set_current_thread_nice(job.options.worker_nice); !s) {
        std::lock_guard lock(mutex_);
        summary_.priority_error = s.error().message;
      }
    run(job);
    running_.store(false);
  });
  return ok_status();
}

void Engine::cancel() { cancel_.store(true); }

RunSummary Engine::wait() {
  if (worker_.joinable()) worker_.join();
  return summary();
}

bool Engine::running() const { return running_.load(); }

std::shared_ptr<const StepResult> Engine::latest() const {
  std::lock_guard lock(mutex_);
  return snapshots_.empty() ? nullptr : snapshots_.back();
}

std::shared_ptr<const StepResult> Engine::at(int step) const {
  std::lock_guard lock(mutex_);
  if (step < 0 || static_cast<std::size_t>(step) >= snapshots_.size()) return nullptr;
  return snapshots_[static_cast<std::size_t>(step)];
}

int Engine::published() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(snapshots_.size());
}

RunSummary Engine::summary() const {
  std::lock_guard lock(mutex_);
  return summary_;
}

void Engine::publish(std::shared_ptr<const StepResult> result) {
  const int step = result->step, steps = result->steps;
  {
    std::lock_guard lock(mutex_);
    snapshots_.push_back(std::move(result));
    summary_.published = static_cast<int>(snapshots_.size());
  }
  if (progress_) progress_(step, steps);
}

// Publishes a complete stored run for the job's key; false (and cache_error set where relevant)
// when there is none or it does not fit this session, seed or database.
bool Engine::serve_from_cache(const Job& job) {
  const session::Session& session = *job.session;
  const database::Database& db = *job.db;
  auto loaded = session::load_results(session.path, recognition::to_string(job.method), job.params_hash);
  const auto note = [&](const std::string& why) {
    std::lock_guard lock(mutex_);
    summary_.cache_error = why;
    return false;
  };
  if (!loaded) return note(loaded.error().message);
  if (!loaded->has_value()) return false;
  const session::StoredRun& run = **loaded;
  if (run.steps.size() != session.steps.size() || run.seed != job.seed ||
      run.database != db.info.content_hash || run.annotations != job.options.annotation_hash ||
      run.revision != results_revision(job.options.extension.get()))
    return false;  // another seed / database / annotations / code revision / a grown session: recompute
  MethodExtension* extension = job.options.extension.get();

  // Convert everything first, so a stored run naming an unknown object publishes nothing.
  std::vector<std::shared_ptr<StepResult>> results;
  std::map<std::int64_t, std::vector<recognition::HypothesisStepRecord>> histories;
  for (const session::StoredStep& s : run.steps) {
    auto r = std::make_shared<StepResult>();
    r->step = s.step;
    r->steps = static_cast<int>(session.steps.size());
    r->valid = s.valid;
    r->from_cache = true;
    r->times = {s.stages.mapping_ms,
                s.stages.features_ms,
                s.stages.pruning_ms,
                s.stages.ransac_ms,
                s.stages.icp_ms,
                s.stages.evaluation_ms,
                s.stages.free_space_ms,
                s.time_ms - s.stages.mapping_ms,
                s.time_ms};
    for (const session::StoredHypothesis& h : s.hypotheses) {
      auto idx = db.find(h.object);
      if (!idx)
        return note(session.path + ": results, step " + std::to_string(s.step) + ": object \"" + h.object +
                    "\" is not in the database");
      TrackedHypothesis t;
      t.hypothesis.id = h.id;
      t.hypothesis.object = static_cast<int>(*idx);
      t.hypothesis.T_world_object = geometry::from_row_major(h.T_world_object);
      t.hypothesis.evaluation.weight = h.weight;
      t.hypothesis.evaluation.wt_cont = h.wt_cont;
      t.hypothesis.evaluation.wt_free = h.wt_free;
      t.hypothesis.evaluation.log_weight = h.log_weight;
      t.hypothesis.origin = h.origin == "evolved"        ? recognition::HypothesisOrigin::evolved
                            : h.origin == "part-fitting" ? recognition::HypothesisOrigin::part_fitting
                                                         : recognition::HypothesisOrigin::ransac;
      t.hypothesis.origin_step = h.origin_step;
      recognition::HypothesisStepRecord rec;
      rec.step = s.step;
      rec.weight = h.weight;
      rec.wt_cont = h.wt_cont;
      rec.wt_free = h.wt_free;
      rec.log_weight = h.log_weight;
      rec.rank = h.rank - 1;
      rec.icp_correction = geometry::from_row_major(h.icp_correction);
      if (t.hypothesis.origin == recognition::HypothesisOrigin::part_fitting) {
        t.history = {rec};  // per-step hypotheses (id = rank): no lineage over steps, as computed
      } else {
        auto& history = histories[h.id];
        history.push_back(rec);
        t.history = history;
      }
      r->hypotheses.push_back(std::move(t));
      r->object_names.push_back(h.object);
    }
    if (extension != nullptr) {  // every step of an extension's run carries its detail
      const std::string where = session.path + ": results, step " + std::to_string(s.step) + ": ";
      if (s.detail_json.empty())
        return note(where + "detail: missing (a " + run.method + " run stores one per step)");
      auto detail = extension->decode(s.step, s.detail_json, db);
      if (!detail) return note(where + detail.error().message);
      r->detail = std::move(*detail);
    }
    results.push_back(std::move(r));
  }
  {
    std::lock_guard lock(mutex_);
    summary_.from_cache = true;
  }
  std::unique_ptr<mapping::SessionMapper> mapper;
  if (job.options.maps)
    mapper = std::make_unique<mapping::SessionMapper>(session.sensors, mapping_params_for(job.params));
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (cancel_.load()) {
      std::lock_guard lock(mutex_);
      summary_.state = RunState::cancelled;
      return true;
    }
    StepResult& r = *results[k];
    if (mapper) {
      mapping::StepMaps maps = mapper->add(session.steps[k]);
      r.cumulative_cloud = std::move(maps.cumulative_cloud);
      r.acquired_step = std::move(maps.acquired_step);
      r.free_space_cloud = std::move(maps.free_space_cloud);
      r.has_maps = true;
      r.contact_tree = std::make_shared<const geometry::KdTree>(r.cumulative_cloud);
    }
    if (session.has_ground_truth) {
      const geometry::Cloud empty;
      const geometry::Cloud& pts =
          job.true_object >= 0 ? db.objects[static_cast<std::size_t>(job.true_object)].model.fine_points
                               : empty;
      const geometry::KdTree* tree =
          job.true_object >= 0 ? &db.objects[static_cast<std::size_t>(job.true_object)].fine_tree : nullptr;
      r.metrics =
          step_metrics(r.hypotheses, job.true_object, pts, session.ground_truth.T_world_object[k], tree);
    }
    if (extension != nullptr) r.detail = extension->restore(r, r.detail);
    publish(std::move(results[k]));
  }
  std::lock_guard lock(mutex_);
  summary_.state = RunState::finished;
  return true;
}

void Engine::run(const Job& job) {
  const session::Session& session = *job.session;
  const database::Database& db = *job.db;
  if (job.options.use_cache && !session.path.empty() && serve_from_cache(job)) return;

  const auto fail = [&](const std::string& message) {
    std::lock_guard lock(mutex_);
    summary_.state = RunState::failed;
    summary_.error = message;
  };
  std::unique_ptr<recognition::Recognizer> recognizer =
      factory_ ? factory_(job.method, db, job.params, job.seed)
               : recognition::make_recognizer(job.method, db, job.params, job.seed);
  if (!recognizer) return fail(std::string("no recogniser for method ") + recognition::to_string(job.method));

  const mapping::MappingParams mparams = mapping_params_for(job.params);
  mapping::SessionMapper mapper(session.sensors, mparams);
  const bool movable = job.method == recognition::Method::bricpsf_movable;
  const geometry::Cloud empty;
  const geometry::Cloud& true_points =
      job.true_object >= 0 ? db.objects[static_cast<std::size_t>(job.true_object)].model.fine_points : empty;
  const geometry::KdTree* true_tree =
      job.true_object >= 0 ? &db.objects[static_cast<std::size_t>(job.true_object)].fine_tree : nullptr;
  std::vector<session::StoredStep> stored;

  for (std::size_t k = 0; k < session.steps.size(); ++k) {
    if (cancel_.load()) break;
    const session::Step& step = session.steps[k];
    const auto t0 = std::chrono::steady_clock::now();
    mapping::StepMaps maps = mapper.add(step);
    geometry::Cloud new_points;
    if (movable && step.valid) new_points = mapping::step_contact_points(step, session.sensors, mparams);
    const double mapping_ms = ms_since(t0);

    recognition::StepInput input;
    input.step = static_cast<int>(k);
    input.valid = step.valid;
    input.contact_cloud = &maps.cumulative_cloud;
    input.free_cloud = &maps.free_space_cloud;
    input.new_points = &new_points;
    input.normals = &maps.cumulative_normals;    // pad normals (params.tactile_normals)
    input.boundary = &maps.cumulative_boundary;  // patch borders (params.patch_border_mask)
    input.features = &maps.cumulative_features;  // Eq 9.1 (params.tactile_image_features)
    input.new_point_features = &maps.step_features;
    const auto t1 = std::chrono::steady_clock::now();
    recognition::StepOutput out = recognizer->step(input, &cancel_);
    const double recognition_ms = ms_since(t1);
    {
      std::lock_guard lock(mutex_);
      ++summary_.recognizer_steps;
    }
    if (out.cancelled || cancel_.load()) break;

    auto r = std::make_shared<StepResult>();
    r->step = static_cast<int>(k);
    r->steps = static_cast<int>(session.steps.size());
    r->valid = step.valid;
    r->times.mapping_ms = mapping_ms;
    r->times.features_ms = out.times.features_ms;
    r->times.pruning_ms = out.times.pruning_ms;
    r->times.ransac_ms = out.times.ransac_ms;
    r->times.icp_ms = out.times.icp_ms;
    r->times.evaluation_ms = out.times.evaluation_ms;
    r->times.free_space_ms = out.times.free_space_ms;
    r->times.recognition_ms = recognition_ms;
    r->times.total_ms = mapping_ms + recognition_ms;
    r->hypotheses = std::move(out.ranked);
    for (const TrackedHypothesis& t : r->hypotheses) {
      const int obj = t.hypothesis.object;
      if (obj < 0 || static_cast<std::size_t>(obj) >= db.objects.size())
        return fail("step " + std::to_string(k) + ": hypothesis " + std::to_string(t.hypothesis.id) +
                    " names object index " + std::to_string(obj) + " outside the database");
      r->object_names.push_back(db.objects[static_cast<std::size_t>(obj)].info.name);
    }
    if (session.has_ground_truth)
      r->metrics = step_metrics(r->hypotheses, job.true_object, true_points,
                                session.ground_truth.T_world_object[k], true_tree);
    stored.push_back(to_stored(*r));
    if (MethodExtension* extension = job.options.extension.get()) {
      r->detail = extension->take_detail(static_cast<int>(k));
      if (!r->detail) return fail("step " + std::to_string(k) + ": the method gave no step detail");
      stored.back().detail_json = extension->encode(*r->detail);
    }
    if (job.options.maps) {
      r->cumulative_cloud = std::move(maps.cumulative_cloud);
      r->acquired_step = std::move(maps.acquired_step);
      r->free_space_cloud = std::move(maps.free_space_cloud);
      r->has_maps = true;
      r->contact_tree = std::make_shared<const geometry::KdTree>(r->cumulative_cloud);
    }
    publish(std::move(r));
  }

  if (stored.size() != session.steps.size()) {  // cancelled: nothing is stored
    std::lock_guard lock(mutex_);
    summary_.state = RunState::cancelled;
    return;
  }
  bool stored_ok = false;
  std::string store_error;
  if (job.options.store && !session.path.empty()) {
    session::StoredRun run;
    run.method = recognition::to_string(job.method);
    run.params_hash = job.params_hash;
    run.params_json = job.options.extension ? job.options.extension->params_json()
                                            : recognition::params_to_json(job.params);
    run.seed = job.seed;
    run.database = db.info.content_hash;
    run.annotations = job.options.annotation_hash;
    run.revision = results_revision(job.options.extension.get());
    run.steps = std::move(stored);
    Status s = session::store_results(session.path, run);
    stored_ok = s.ok();
    if (!s) store_error = s.error().message;
  }
  std::lock_guard lock(mutex_);
  summary_.state = RunState::finished;
  summary_.stored = stored_ok;
  summary_.store_error = store_error;
}

}  // namespace haptoscope::engine
