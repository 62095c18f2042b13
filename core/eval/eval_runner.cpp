#include "core/eval/eval_runner.hpp"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "core/annotation/annotated_session.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/engine/engine.hpp"

namespace haptoscope::eval {
namespace {

// The session as recognition sees it (annotations applied) and the annotations' results hash.
struct AnnotatedSession {
  session::Session session;
  std::string annotation_hash;
};

Result<AnnotatedSession> read_annotated(const std::string& path) {
  auto recorded = session::read_session(path);
  if (!recorded) return recorded.error();
  auto annotations = annotation::read_annotations(*recorded);
  if (!annotations) return annotations.error();
  return AnnotatedSession{annotation::annotated_session(*recorded, *annotations),
                          annotation::results_hash(*recorded, *annotations)};
}

Result<SessionOutcome> run_one(const std::string& path, const database::Database& db,
                               recognition::Method method, const recognition::RecognitionParams& params,
                               const MethodHooks& hooks) {
  const auto t0 = std::chrono::steady_clock::now();
  auto annotated = read_annotated(path);
  if (!annotated) return annotated.error();
  const session::Session* session = &annotated->session;
  if (!session->has_ground_truth)
    return make_error(path, "", "the session has no ground truth (eval needs the true object and pose)");
  engine::Engine eng;
  engine::RunOptions options;
  options.maps = false;  // metrics only
  options.annotation_hash = annotated->annotation_hash;
  if (hooks.prepare) {
    auto extension = hooks.prepare(*session, eng);
    if (!extension) return make_error(path, "", extension.error().message);
    options.extension = *extension;
  }
  if (Status s = eng.start(*session, db, method, params, std::nullopt, options); !s) return s.error();
  const engine::RunSummary summary = eng.wait();
  if (summary.state != engine::RunState::finished)
    return make_error(path, "",
                      std::string("run ") + engine::to_string(summary.state) +
                          (summary.error.empty() ? "" : ": " + summary.error));
  SessionOutcome out;
  out.record.session = path;
  out.record.object = session->ground_truth.object;
  for (int k = 0; k < eng.published(); ++k) {
    const auto r = eng.at(k);
    if (!r->metrics) return make_error(path, "step " + std::to_string(k), "no ground-truth metrics");
    const engine::GroundTruthMetrics& m = *r->metrics;
    out.record.steps.push_back({r->step, m.correct, m.true_rank, m.pose_error_m, m.position_error_m,
                                m.orientation_error_rad, r->times.total_ms, m.symmetric_pose_error_m});
  }
  if (hooks.finish)
    if (Status s = hooks.finish(*session, eng, out.record); !s)
      return make_error(path, "", s.error().message);
  out.from_cache = summary.from_cache;
  out.stored = summary.stored;
  out.store_error = summary.store_error;
  out.cache_error = summary.cache_error;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

Result<std::vector<CheckedSession>> check_sessions(const std::vector<std::string>& paths,
                                                   const database::Database& db) {
  if (paths.empty()) return Error{"eval: give at least one SESSION file"};
  std::vector<CheckedSession> out;
  std::string unreadable, no_truth, unknown;
  for (const std::string& p : paths) {
    auto a = read_annotated(p);
    if (!a) {
      unreadable += "\n  " + a.error().message;
      continue;
    }
    const session::Session& s = a->session;
    if (!s.has_ground_truth || s.ground_truth.object.empty())
      no_truth += "\n  " + p;
    else if (!db.find(s.ground_truth.object))
      unknown += "\n  " + p + " (object \"" + s.ground_truth.object + "\")";
    out.push_back({p, s.metadata, s.ground_truth.object, s.steps.size()});
  }
  std::string message;
  if (!unreadable.empty()) message += "sessions that cannot be read:" + unreadable;
  if (!no_truth.empty())
    message += std::string(message.empty() ? "" : "\n") +
               "sessions without ground truth (eval needs the true object and pose):" + no_truth;
  if (!unknown.empty())
    message += std::string(message.empty() ? "" : "\n") + "sessions whose ground-truth object is not in " +
               db.info.path + ":" + unknown;
  if (!message.empty()) return Error{message};
  return out;
}

Result<recognition::Method> resolve_method(const std::vector<CheckedSession>& sessions,
                                           std::optional<recognition::Method> requested) {
  if (requested) return *requested;
  std::optional<recognition::Method> method;
  for (const CheckedSession& s : sessions) {
    const recognition::Method m = engine::default_method(s.metadata);
    if (method && *method != m)
      return Error{"eval: the sessions mix static and movable recordings (" + s.path + " is " +
                   (s.metadata.movable ? "movable" : "static") +
                   "), so there is no single default method: give --method"};
    method = m;
  }
  return method.value_or(recognition::Method::bricpsf);
}

Result<std::vector<SessionOutcome>> run_sessions(const std::vector<std::string>& paths,
                                                 const database::Database& db, recognition::Method method,
                                                 const recognition::RecognitionParams& params, int jobs,
                                                 const OutcomeFn& on_done, const MethodHooks& hooks) {
  const std::size_t n = paths.size();
  std::vector<std::optional<SessionOutcome>> outcomes(n);
  std::vector<std::optional<Error>> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex done_mutex;
  const auto worker = [&] {
    for (;;) {
      if (failed.load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      auto r = run_one(paths[i], db, method, params, hooks);
      if (!r) {
        errors[i] = r.error();
        failed.store(true);
        return;
      }
      outcomes[i] = std::move(*r);
      if (on_done) {
        std::lock_guard lock(done_mutex);
        on_done(i, *outcomes[i]);
      }
    }
  };
  const int workers = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (std::size_t i = 0; i < n; ++i)
    if (errors[i]) return *errors[i];
  std::vector<SessionOutcome> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!outcomes[i]) return make_error(paths[i], "", "not run");  // unreachable without a failure
    out.push_back(std::move(*outcomes[i]));
  }
  return out;
}

}  // namespace haptoscope::eval
