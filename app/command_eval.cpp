// haptoscope eval: run many sessions with one method and report per step, with METHOD.md §11's
// definitions, the recognition rate, the pose error (mean, 95 % CI, 4 cm bound), the position and
// orientation errors and the mean step time (issue 4 §3). --shard i/n runs a deterministic part of
// the session list; --merge combines the shards' --json outputs into the unsharded report.
// --method parts (issue 6): recognition by parts, stored and served like `run --method parts`, with
// the part recognition rate per step besides the object's (core/eval/parts_eval.hpp, part_rate.hpp).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/parts_args.hpp"
#include "app/recognition_args.hpp"
#include "core/database/database.hpp"
#include "core/eval/eval_report.hpp"
#include "core/eval/eval_runner.hpp"
#include "core/eval/parts_eval.hpp"
#include "core/eval/shard.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::app {

namespace {

using recognition::Method;

const std::vector<FlagSpec> kEvalFlags = [] {
  std::vector<FlagSpec> flags = {
      {"db", true, "DB: the object database (required unless --merge)"},
  };
  for (const FlagSpec& f : recognition_flag_specs()) flags.push_back(f);
  flags.insert(
      flags.end(),
      {
          {"jobs", true, "N: sessions run in parallel, one engine each (default 1)"},
          {"json", false, "print one JSON object (aggregates and the per-run values) instead of the table"},
          {"csv", true, "FILE: also write the per-step aggregates as CSV"},
          {"shard", true,
           "i/n: run only sessions at positions k (0-based) with k mod n == i-1; merge with --merge"},
          {"merge", false, "combine the --json outputs of shards given as arguments (SHARD.json...)"},
          {"help", false, "this text"},
      });
  return flags;
}();

constexpr const char* kSynopsis =
    "haptoscope eval --db DB SESSION... [--method "
    "batch-ransac|batch-ransac-icp|bricpsf|bricpsf-movable|parts] "
    "[--params FILE.json] [--set name=value]... [--no-free-space] [--jobs N] [--json] [--csv FILE] "
    "[--shard i/n]\n"
    "       haptoscope eval --merge SHARD.json... [--json] [--csv FILE]";

struct EvalArgs {
  std::vector<std::string> sessions;  // whole list, as given
  std::string db_path;
  std::optional<Method> method;
  recognition::RecognitionParams params;
  bool parts = false;               // --method parts (parts_params, not params)
  parts::PartsParams parts_params;  // the parts defaults, then --params / --set (app/parts_args.hpp)
  int jobs = 1;
  eval::Shard shard;
  bool json = false;
  std::optional<std::string> csv;
};

Result<EvalArgs> eval_args_from(const ParsedArgs& a) {
  EvalArgs r;
  r.sessions = a.positional;
  if (r.sessions.empty()) return Error{"eval: give at least one SESSION file"};
  auto db = a.get("db");
  if (!db) return Error{"eval: --db DB is required"};
  r.db_path = *db;
  if (a.get("method") == std::optional<std::string>("parts")) {
    auto p = parts_params_from(a);
    if (!p) return p.error();
    r.parts = true;
    r.method = Method::parts;
    r.parts_params = *p;
  } else {
    auto recognition = recognition_args_from(a);
    if (!recognition) return recognition.error();
    r.method = recognition->method;
    r.params = recognition->params;
  }
  if (auto j = a.get("jobs")) {
    auto v = parse_integer(*j, "jobs");
    if (!v) return v.error();
    if (*v < 1 || *v > 256) return Error{"--jobs: expected 1..256, got " + *j};
    r.jobs = static_cast<int>(*v);
  }
  if (auto s = a.get("shard")) {
    auto shard = eval::parse_shard(*s);
    if (!shard) return shard.error();
    r.shard = *shard;
  }
  r.json = a.has("json");
  r.csv = a.get("csv");
  return r;
}

void print_table(const eval::EvalReport& report) {
  const auto aggregates = eval::aggregate_runs(eval::records_of(report));
  const bool parts = eval::has_part_metrics(report);
  std::printf("%zu runs, method %s, params hash %s\n", report.runs.size(), report.header.method.c_str(),
              report.header.params_hash.c_str());
  std::printf(
      "step  runs  recognised  pose err (mm)  95%% CI (mm)  position (mm)  orientation (deg)  time (ms)%s\n",
      parts ? "  part top-5  part id  part ADD-S (mm)" : "");
  for (const eval::StepAggregate& a : aggregates) {
    std::printf("%4d  %4d  %8.1f %%  %12.2f%s  %11.2f  %13.2f  %17.2f  %9.1f", a.step, a.runs,
                100.0 * a.recognition_rate, 1000.0 * a.pose_error_m, a.correct_runs == 0 ? "*" : " ",
                1000.0 * a.pose_error_ci95_m, 1000.0 * a.position_error_m,
                a.orientation_error_rad * 180.0 / std::numbers::pi, a.time_ms);
    if (parts)
      std::printf("  %8.1f %%  %5.1f %%  %14.2f%s", 100.0 * a.part_recognition_rate, 100.0 * a.part_id_rate,
                  1000.0 * a.part_pose_error_m, a.part_correct_runs == 0 ? "*" : " ");
    std::printf("\n");
  }
  bool none_correct = false;
  for (const eval::StepAggregate& a : aggregates) none_correct = none_correct || a.correct_runs == 0;
  if (none_correct)
    std::printf(
        "(* no run correct at this step: errors at their bounds 40 mm, 40 mm, 1 rad, METHOD.md §11)\n");
  std::printf("errors: mean over the runs whose top-1 is the true object; CI: Student t over those runs\n");
  if (parts)
    std::printf(
        "part top-5: runs with a correct part (a part of the true object within %.0f mm ADD-S of its true "
        "pose) among some region's top %d matches; part id: the same at any pose; part ADD-S: mean over "
        "the part-correct runs (* none: the 40 mm bound)\n",
        1000.0 * eval::kPartPoseTolerance, eval::kPartTopK);
}

int output(const eval::EvalReport& report, bool json, const std::optional<std::string>& csv) {
  if (csv) {
    std::ofstream out(*csv, std::ios::binary | std::ios::trunc);
    out << eval::aggregates_csv(eval::aggregate_runs(eval::records_of(report)));
    out.close();
    if (!out) {
      std::fprintf(stderr, "haptoscope: %s: cannot write the CSV file\n", csv->c_str());
      return 2;
    }
  }
  if (json)
    std::printf("%s\n", eval::report_to_json(report).c_str());
  else
    print_table(report);
  return 0;
}

int run_merge(const ParsedArgs& a) {
  for (const char* flag : {"db", "method", "params", "set", "no-free-space", "jobs", "shard"})
    if (a.has(flag)) {
      std::fprintf(stderr,
                   "haptoscope: eval --merge: --%s does not apply (give SHARD.json files, --json, --csv)\n",
                   flag);
      return 2;
    }
  if (a.positional.empty()) {
    std::fprintf(stderr, "haptoscope: eval --merge: give the SHARD.json files to merge\n");
    return 2;
  }
  std::vector<std::pair<std::string, eval::EvalReport>> shards;
  for (const std::string& file : a.positional) {
    auto r = eval::read_report(file);
    if (!r) {
      std::fprintf(stderr, "haptoscope: %s\n", r.error().message.c_str());
      return 2;
    }
    shards.emplace_back(file, std::move(*r));
  }
  auto merged = eval::merge_reports(shards);
  if (!merged) {
    std::fprintf(stderr, "haptoscope: %s\n", merged.error().message.c_str());
    return 2;
  }
  return output(*merged, a.has("json"), a.get("csv"));
}

}  // namespace

int run_eval(const std::vector<std::string>& args) {
  auto parsed = parse_args(args, kEvalFlags, "eval");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", usage_of(kSynopsis, kEvalFlags).c_str());
    return 0;
  }
  if (parsed->has("merge")) return run_merge(*parsed);
  auto options = eval_args_from(*parsed);
  if (!options) {
    std::fprintf(stderr, "haptoscope: %s\n", options.error().message.c_str());
    return 2;
  }
  const EvalArgs& o = *options;
  auto db = database::load_database(o.db_path);
  if (!db) {
    std::fprintf(stderr, "haptoscope: %s\n", db.error().message.c_str());
    return 2;
  }
  // Check the whole list (not only this shard's part): every shard sees the same errors.
  auto summaries = eval::check_sessions(o.sessions, *db);
  if (!summaries) {
    std::fprintf(stderr, "haptoscope: %s\n", summaries.error().message.c_str());
    return 2;
  }
  auto method = eval::resolve_method(*summaries, o.method);
  if (!method) {
    std::fprintf(stderr, "haptoscope: %s\n", method.error().message.c_str());
    return 2;
  }
  std::shared_ptr<eval::PartsEvaluation> parts_eval;
  eval::MethodHooks hooks;
  recognition::RecognitionParams params = o.params;
  std::string params_hash = recognition::params_hash(o.params);
  std::string params_json = recognition::params_to_json(o.params);
  if (o.parts) {
    std::string movable;
    for (const eval::CheckedSession& s : *summaries)
      if (s.metadata.movable) movable += "\n  " + s.path;
    if (!movable.empty()) {
      std::fprintf(stderr, "haptoscope: --method parts is for static objects; movable sessions:%s\n",
                   movable.c_str());
      return 2;
    }
    auto opened = eval::PartsEvaluation::open(o.db_path, *db, o.parts_params);
    if (!opened) {
      std::fprintf(stderr, "haptoscope: %s\n", opened.error().message.c_str());
      return 2;
    }
    parts_eval = *opened;
    hooks = parts_eval->hooks();
    params = o.parts_params.filter;
    params_hash = parts_eval->params_hash();
    params_json = parts_eval->params_json();
  }

  const std::vector<std::size_t> positions = eval::shard_positions(o.sessions.size(), o.shard);
  std::vector<std::string> mine;
  for (std::size_t p : positions) mine.push_back(o.sessions[p]);
  std::fprintf(
      stderr, "eval: %zu sessions%s, method %s, params hash %s, database %s (%zu objects), %d job%s\n",
      mine.size(),
      o.shard.whole() ? ""
                      : (" (shard " + std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count) +
                         " of " + std::to_string(o.sessions.size()) + ")")
                            .c_str(),
      recognition::to_string(*method), params_hash.c_str(), o.db_path.c_str(), db->objects.size(), o.jobs,
      o.jobs == 1 ? "" : "s");
  std::size_t done = 0, cached = 0, stored = 0;
  auto outcomes = eval::run_sessions(
      mine, *db, *method, params, o.jobs,
      [&](std::size_t i, const eval::SessionOutcome& out) {
        ++done;
        cached += out.from_cache ? 1 : 0;
        stored += out.stored ? 1 : 0;
        std::fprintf(stderr, "[%zu/%zu] %s  %s  %zu steps  %s %.1f s\n", done, mine.size(), mine[i].c_str(),
                     out.record.object.c_str(), out.record.steps.size(),
                     out.from_cache ? "cached" : "computed", out.seconds);
        if (!out.from_cache && !out.stored)
          std::fprintf(stderr, "haptoscope: warning: %s: results not stored: %s\n", mine[i].c_str(),
                       out.store_error.c_str());
        if (!out.cache_error.empty())
          std::fprintf(stderr, "haptoscope: warning: %s: stored results not used: %s\n", mine[i].c_str(),
                       out.cache_error.c_str());
      },
      hooks);
  if (!outcomes) {
    std::fprintf(stderr, "haptoscope: %s\n", outcomes.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr,
               "results: %zu computed and stored in their sessions, %zu served from the sessions' cache\n",
               stored, cached);

  eval::EvalReport report;
  report.header.method = recognition::to_string(*method);
  report.header.params_hash = params_hash;
  report.header.params_json = params_json;
  report.header.database_hash = db->info.content_hash;
  report.header.sessions_total = o.sessions.size();
  report.header.sessions_hash = eval::sessions_hash(o.sessions);
  report.shard = o.shard;
  for (std::size_t i = 0; i < positions.size(); ++i)
    report.runs.push_back({positions[i], std::move((*outcomes)[i].record)});
  return output(report, o.json, o.csv);
}

}  // namespace haptoscope::app
