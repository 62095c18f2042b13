// haptoscope run: recognise the object of a session step by step (issue 4 §3) with the engine, store
// the results in the session and print per step the top-1 object, the rank of the ground-truth
// object, the pose error and the step time (or, with --json, one JSON object).

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/recognition_args.hpp"
#include "app/run_output.hpp"
#include "core/annotation/annotated_session.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/database/database.hpp"
#include "core/engine/engine.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {

namespace {

using recognition::Method;

const std::vector<FlagSpec> kRunFlags =
    run_flag_specs("DB: the object database (required)",
                   "K: hypotheses listed per step (text: under each step line; JSON: default all)");

constexpr const char* kSynopsis =
    "haptoscope run SESSION --db DB [--method batch-ransac|batch-ransac-icp|bricpsf|bricpsf-movable] "
    "[--params FILE.json] [--set name=value]... [--no-free-space] [--top K] [--seed S] [--json]";

struct RunArgs {
  std::string session_path, db_path;
  std::optional<Method> method;
  recognition::RecognitionParams params;
  int top = -1;  // -1: JSON all, text only the top-1 line
  std::optional<std::uint64_t> seed;
  bool json = false;
};

Result<RunArgs> run_args_from(const ParsedArgs& a) {
  RunArgs r;
  if (a.positional.size() != 1)
    return Error{a.positional.empty() ? "run: give one SESSION file"
                                      : "run: unexpected argument \"" + a.positional[1] + "\""};
  r.session_path = a.positional[0];
  auto db = a.get("db");
  if (!db) return Error{"run: --db DB is required"};
  r.db_path = *db;
  auto recognition = recognition_args_from(a);
  if (!recognition) return recognition.error();
  r.method = recognition->method;
  r.params = recognition->params;
  auto output = run_output_args_from(a);
  if (!output) return output.error();
  r.top = output->top;
  r.seed = output->seed;
  r.json = output->json;
  return r;
}

void print_step_line(const engine::StepResult& r, bool has_gt, int top) {
  char weight[32] = "-", rank[32] = "-", error[32] = "-";
  const char* object = "(none)";
  if (!r.hypotheses.empty()) {
    object = r.object_names.front().c_str();
    std::snprintf(weight, sizeof(weight), "%.4g", r.hypotheses.front().hypothesis.weight());
  }
  if (has_gt && r.metrics) {
    if (r.metrics->true_rank >= 0)
      std::snprintf(rank, sizeof(rank), "%d", r.metrics->true_rank + 1);
    else
      std::snprintf(rank, sizeof(rank), "none");
    std::snprintf(error, sizeof(error), "%.2f%s", 1000.0 * r.metrics->pose_error_m,
                  r.metrics->correct ? "" : "*");
  }
  std::printf("%4d  %-5s  %-24s %10s  %7s  %13s  %9.1f\n", r.step, r.valid ? "yes" : "no", object, weight,
              rank, error, r.times.total_ms);
  const int extra = top < 0 ? 0 : std::min<int>(top, static_cast<int>(r.hypotheses.size()));
  for (int i = 0; i < extra; ++i) {
    const auto& h = r.hypotheses[static_cast<std::size_t>(i)].hypothesis;
    std::printf("        #%-3d %-24s weight %-10.4g id %lld, %s at step %d\n", i + 1,
                r.object_names[static_cast<std::size_t>(i)].c_str(), h.weight(), static_cast<long long>(h.id),
                recognition::to_string(h.origin), h.origin_step);
  }
  std::fflush(stdout);
}

}  // namespace

int run_run_parts(const std::vector<std::string>& args);  // app/command_run_parts.cpp

int run_run(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--method" && args[i + 1] == "parts") return run_run_parts(args);
  auto parsed = parse_args(args, kRunFlags, "run");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", usage_of(kSynopsis, kRunFlags).c_str());
    return 0;
  }
  auto options = run_args_from(*parsed);
  if (!options) {
    std::fprintf(stderr, "haptoscope: %s\n", options.error().message.c_str());
    return 2;
  }
  const RunArgs& o = *options;
  auto recorded = session::read_session(o.session_path);
  if (!recorded) {
    std::fprintf(stderr, "haptoscope: %s\n", recorded.error().message.c_str());
    return 2;
  }
  // The annotations feed the run (docs/annotations.md): invalid steps skipped, masked sensels
  // ignored, the edited ground truth for the metrics; their hash is part of the results cache key.
  auto annotations = annotation::read_annotations(*recorded);
  if (!annotations) {
    std::fprintf(stderr, "haptoscope: %s\n", annotations.error().message.c_str());
    return 2;
  }
  const std::optional<session::Session> session = annotation::annotated_session(*recorded, *annotations);
  auto db = database::load_database(o.db_path);
  if (!db) {
    std::fprintf(stderr, "haptoscope: %s\n", db.error().message.c_str());
    return 2;
  }
  const Method method = o.method.value_or(engine::default_method(session->metadata));
  const bool has_gt = session->has_ground_truth;
  // What the engine runs, hashes and stores: sigma_eef < 0 (the default) from the session's preset.
  const recognition::RecognitionParams effective =
      engine::effective_params(o.params, method, session->metadata);
  if (Status s = engine::check_compatible(*session, *db, effective); !s) {
    std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
    return 2;
  }

  engine::Engine eng;
  bool any_wrong = false;  // a step whose top-1 is not the true object (footnote)
  engine::RunOptions run_options;
  run_options.maps = false;  // the CLI prints no clouds
  run_options.annotation_hash = annotation::results_hash(*recorded, *annotations);
  if (!o.json) {
    std::printf("session %s: %zu steps, ground truth %s\n", o.session_path.c_str(), session->steps.size(),
                has_gt ? session->ground_truth.object.c_str() : "(none)");
    std::printf("method %s, params hash %s, seed %llu, database %s (%zu objects)\n",
                recognition::to_string(method), recognition::params_hash(effective).c_str(),
                static_cast<unsigned long long>(o.seed.value_or(session->metadata.seed)), o.db_path.c_str(),
                db->objects.size());
    if (o.params.sigma_eef < 0.0 && effective.sigma_eef > 0.0)
      std::printf(
          "sigma_eef %g m (per-step EEF offsets, from the session's %s preset; --set sigma_eef=0: off)\n",
          effective.sigma_eef, session->metadata.preset.c_str());
    std::printf("step  valid  top-1 object                 weight  gt rank  pose err (mm)  time (ms)\n");
    std::fflush(stdout);
    eng.set_progress([&](int step, int) {
      if (auto r = eng.at(step)) {
        print_step_line(*r, has_gt, o.top);
        any_wrong = any_wrong || (r->metrics && !r->metrics->correct);
      }
    });
  }
  if (Status s = eng.start(*session, *db, method, o.params, o.seed, run_options); !s) {
    std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
    return 2;
  }
  const engine::RunSummary summary = eng.wait();
  if (summary.state != engine::RunState::finished) {
    std::fprintf(stderr, "haptoscope: run %s%s%s\n", engine::to_string(summary.state),
                 summary.error.empty() ? "" : ": ", summary.error.c_str());
    return 1;
  }
  if (!summary.cache_error.empty())
    std::fprintf(stderr, "haptoscope: warning: stored results not used: %s\n", summary.cache_error.c_str());

  if (o.json) {
    nlohmann::ordered_json j;
    j["session"] = o.session_path;
    j["method"] = recognition::to_string(method);
    j["params"] = nlohmann::ordered_json::parse(recognition::params_to_json(summary.params));
    j["params_hash"] = summary.params_hash;
    nlohmann::ordered_json steps = nlohmann::ordered_json::array();
    for (int k = 0; k < eng.published(); ++k) {
      const auto r = eng.at(k);
      nlohmann::ordered_json s;
      s["step"] = r->step;
      s["time_ms"] = r->times.total_ms;
      s["valid"] = r->valid;
      nlohmann::ordered_json hyps = nlohmann::ordered_json::array();
      const std::size_t n =
          o.top < 0 ? r->hypotheses.size() : std::min(r->hypotheses.size(), static_cast<std::size_t>(o.top));
      for (std::size_t i = 0; i < n; ++i) {
        const auto& h = r->hypotheses[i].hypothesis;
        hyps.push_back({{"rank", static_cast<int>(i) + 1},
                        {"id", h.id},
                        {"object", r->object_names[i]},
                        {"weight", h.weight()},
                        {"T_world_object", matrix_json(h.T_world_object)},
                        {"origin", recognition::to_string(h.origin)}});
      }
      s["hypotheses"] = std::move(hyps);
      steps.push_back(std::move(s));
    }
    j["steps"] = std::move(steps);
    if (has_gt && !session->ground_truth.T_world_object.empty())
      j["ground_truth"] = {{"object", session->ground_truth.object},
                           {"T_world_object", matrix_json(session->ground_truth.T_world_object.back())}};
    else
      j["ground_truth"] = nullptr;
    std::printf("%s\n", j.dump(2).c_str());
  } else if (any_wrong) {
    std::printf("(* top-1 is not the ground-truth object: pose error bounded at 40 mm, METHOD.md §11)\n");
  }

  const char* key_method = recognition::to_string(method);
  if (summary.from_cache) {
    std::fprintf(o.json ? stderr : stdout, "results: cached in %s (%s, params hash %s); nothing recomputed\n",
                 o.session_path.c_str(), key_method, summary.params_hash.c_str());
  } else if (summary.stored) {
    std::fprintf(o.json ? stderr : stdout, "results: stored in %s (%s, params hash %s)\n",
                 o.session_path.c_str(), key_method, summary.params_hash.c_str());
  } else {
    std::fprintf(stderr, "haptoscope: warning: results not stored: %s\n", summary.store_error.c_str());
  }
  return 0;
}

}  // namespace haptoscope::app
