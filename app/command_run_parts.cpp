// haptoscope run SESSION --db DB --method parts: recognition by parts (thesis §9.3, docs/parts.md) over
// a recorded session: per step the regions (cumulative edges) with their status, their part matches
// and the exit strategy, the part-fitting object hypotheses and the request to the explorer. Text per
// step or, with --json, the schema of `run` plus per step "regions" and "request". Runs through the
// engine (parts::PartsEngineRun): the results are stored in the session's results table (method
// "parts", the parts params hash) and a second identical command reads them back without recomputing.

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_args.hpp"
#include "app/parts_args.hpp"
#include "app/recognition_args.hpp"
#include "app/run_output.hpp"
#include "core/annotation/annotated_session.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/database/database.hpp"
#include "core/database/part_store.hpp"
#include "core/engine/engine.hpp"
#include "core/engine/session_params.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/parts_engine.hpp"
#include "core/parts/parts_run_key.hpp"
#include "core/parts/recording_params.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {

namespace {

const std::vector<FlagSpec> kPartsFlags =
    run_flag_specs("DB: the object database, built with --parts (required)",
                   "K: object hypotheses listed per step (default: JSON all, text 0)");

constexpr const char* kSynopsis =
    "haptoscope run SESSION --db DB --method parts [--params FILE.json] [--set name=value]... "
    "[--no-free-space] [--top K] [--seed S] [--json]\n"
    "  --params / --set set the region filters' BRICPSF parameters (defaults: docs/parts.md)";

std::string request_text(const std::optional<exploration::ExplorationRequest>& r) {
  return r ? exploration::format_request(*r).substr(8) : "-";  // without "request="
}

std::string part_name(const parts::PartsStepView& v, int part) {
  auto it = v.part_labels.find(part);
  return it == v.part_labels.end() ? std::string("?") : it->second.name;
}

// One text line per step (and --top K hypothesis lines), as printed before the results were stored.
void print_parts_line(const engine::StepResult& r, const parts::PartsStepView& v, int top) {
  const parts::PartsStepOutput& o = v.out;
  int alive = 0, recognised = 0;
  for (const auto& g : o.regions)
    if (g.status != parts::RegionStatus::deleted) {
      ++alive;
      recognised += g.exit.recognised ? 1 : 0;
    }
  char rank[16] = "-", error[32] = "-", weight[32] = "-";
  std::string object = "(none)";
  std::size_t nparts = 0;
  if (!o.objects.empty()) {
    object = v.object_names.front();
    std::snprintf(weight, sizeof weight, "%.4g", o.objects.front().weight);
    nparts = o.objects.front().parts.size();
  }
  if (r.metrics) {
    if (r.metrics->true_rank >= 0)
      std::snprintf(rank, sizeof rank, "%d", r.metrics->true_rank + 1);
    else
      std::snprintf(rank, sizeof rank, "none");
    std::snprintf(error, sizeof error, "%.2f%s", 1000.0 * r.metrics->pose_error_m,
                  r.metrics->correct ? "" : "*");
  }
  std::printf("%4d  %7d  %6d  %-24s %6s  %5zu  %7s  %13s  %9.1f  %s\n", r.step, alive, recognised,
              object.c_str(), weight, nparts, rank, error, r.times.total_ms, request_text(o.request).c_str());
  const int extra = top < 0 ? 0 : std::min<int>(top, static_cast<int>(o.objects.size()));
  for (int i = 0; i < extra; ++i) {
    const auto& h = o.objects[static_cast<std::size_t>(i)];
    std::printf("        #%-3d %-24s weight %-10.4g parts %zu\n", i + 1,
                v.object_names[static_cast<std::size_t>(i)].c_str(), h.weight, h.parts.size());
  }
  std::fflush(stdout);
}

// One step of --json: the keys of `run --json` plus regions, request, times_ms and metrics.
nlohmann::ordered_json parts_step_json_out(const engine::StepResult& r, const parts::PartsStepView& v,
                                           int top) {
  const parts::PartsStepOutput& o = v.out;
  nlohmann::ordered_json j;
  j["step"] = r.step;
  j["time_ms"] = r.times.total_ms;
  j["valid"] = r.valid;
  nlohmann::ordered_json hyps = nlohmann::ordered_json::array();
  const std::size_t n =
      top < 0 ? o.objects.size() : std::min(o.objects.size(), static_cast<std::size_t>(top));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& h = o.objects[i];
    nlohmann::ordered_json fitted = nlohmann::ordered_json::array();
    for (const auto& p : h.parts) {
      const auto& region = o.fitting_input[static_cast<std::size_t>(p.region)];
      const auto& m = region.matches[static_cast<std::size_t>(p.match)];
      fitted.push_back({{"region", region.region}, {"part", part_name(v, m.part)}, {"errors", p.errors}});
    }
    hyps.push_back({{"rank", static_cast<int>(i) + 1},
                    {"id", static_cast<int>(i)},  // part-fitting hypotheses are per step
                    {"object", v.object_names[i]},
                    {"weight", h.weight},
                    {"T_world_object", matrix_json(h.T_world_object)},
                    {"origin", "part-fitting"},
                    {"parts", std::move(fitted)}});
  }
  j["hypotheses"] = std::move(hyps);
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  for (const auto& g : o.regions) {
    nlohmann::ordered_json matches = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < g.matches.size() && i < 5; ++i) {
      const auto& m = g.matches[i];
      const auto it = v.part_labels.find(m.part);
      const parts::PartLabel label = it == v.part_labels.end() ? parts::PartLabel{} : it->second;
      matches.push_back({{"rank", static_cast<int>(i) + 1},
                         {"part", label.name},
                         {"object", label.object},
                         {"part_index", label.part_index},
                         {"weight", m.weight},
                         {"T_world_part", matrix_json(m.T_world_part)}});
    }
    regions.push_back({{"id", g.id},
                       {"status", parts::to_string(g.status)},
                       {"points", g.points},
                       {"merged_from", g.merged_from},
                       {"merged_into", g.merged_into},
                       {"evolved", g.evolved},
                       {"overlap", g.exit.overlap},
                       {"quality", g.exit.quality},
                       {"recognised", g.exit.recognised},
                       {"matches", std::move(matches)}});
  }
  j["regions"] = std::move(regions);
  j["request"] = o.request ? nlohmann::ordered_json(exploration::format_request(*o.request))
                           : nlohmann::ordered_json(nullptr);
  j["times_ms"] = {{"mapping", r.times.mapping_ms + v.edges_ms},
                   {"regions", o.times.regions_ms},
                   {"filters", o.times.filters_ms},
                   {"fitting", o.times.fitting_ms}};
  if (r.metrics)
    j["metrics"] = {{"true_rank", r.metrics->true_rank},
                    {"correct", r.metrics->correct},
                    {"pose_error_m", r.metrics->pose_error_m}};
  return j;
}

}  // namespace

int run_run_parts(const std::vector<std::string>& args) {
  auto parsed = parse_args(args, kPartsFlags, "run");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", usage_of(kSynopsis, kPartsFlags).c_str());
    return 0;
  }
  const auto fail = [](const std::string& m) {
    std::fprintf(stderr, "haptoscope: %s\n", m.c_str());
    return 2;
  };
  if (parsed->positional.size() != 1) return fail("run: give one SESSION file");
  auto db_path = parsed->get("db");
  if (!db_path) return fail("run: --db DB is required");
  auto parts_params = parts_params_from(*parsed);
  if (!parts_params) return fail(parts_params.error().message);
  const parts::PartsParams params = *parts_params;
  auto output = run_output_args_from(*parsed);
  if (!output) return fail(output.error().message);
  const int top = output->top;
  const std::optional<std::uint64_t> seed = output->seed;
  const bool json = output->json;
  const std::string& session_path = parsed->positional[0];

  auto recorded = session::read_session(session_path);
  if (!recorded) return fail(recorded.error().message);
  auto annotations = annotation::read_annotations(*recorded);
  if (!annotations) return fail(annotations.error().message);
  const std::optional<session::Session> session = annotation::annotated_session(*recorded, *annotations);
  if (session->metadata.movable) return fail(session_path + ": --method parts is for static objects");
  auto db = database::load_database(*db_path);
  if (!db) return fail(db.error().message);
  // The part set's identity (cheap: no part is decoded) is part of the results key; the part
  // database itself is loaded only when the run is computed.
  auto part_set = parts::part_set_identity(*db_path);
  if (!part_set) return fail(part_set.error().message);
  auto part_summary = database::read_parts_summary(*db_path);
  if (!part_summary) return fail(part_summary.error().message);
  const std::uint64_t run_seed = seed.value_or(session->metadata.seed);
  const bool has_gt = session->has_ground_truth;
  if (Status s = engine::check_compatible(*session, *db, params.filter); !s) return fail(s.error().message);
  // The filter parameters the engine runs (and seeds the region filters from): defaults resolved.
  const recognition::RecognitionParams filter =
      engine::effective_params(params.filter, recognition::Method::parts, session->metadata);

  auto run = std::make_shared<parts::PartsEngineRun>(
      *session, params, *part_set,
      [&](const database::Database& objects) -> Result<std::shared_ptr<const parts::PartDatabase>> {
        auto part_db = parts::load_part_database(objects, *db_path);
        if (!part_db) return part_db.error();
        return std::shared_ptr<const parts::PartDatabase>(
            std::make_shared<const parts::PartDatabase>(std::move(*part_db)));
      },
      /*geometry=*/false);
  engine::Engine eng;
  eng.set_recognizer_factory(run->factory());
  engine::RunOptions options;
  options.maps = false;  // the CLI prints no clouds
  options.annotation_hash = annotation::results_hash(*recorded, *annotations);
  options.extension = run;

  if (!json) {
    std::printf("session %s: %zu steps, ground truth %s\n", session_path.c_str(), session->steps.size(),
                has_gt ? session->ground_truth.object.c_str() : "(none)");
    std::printf("method parts, filter params hash %s, seed %llu, database %s (%zu objects, %zu parts)\n",
                recognition::params_hash(filter).c_str(), static_cast<unsigned long long>(run_seed),
                db_path->c_str(), db->objects.size(), part_summary->rows.size());
    std::printf("edges: part_edge_max_rise %g (%s)\n", run->params().regions.edge_max_rise,
                parts::to_string(parts::edge_max_rise_source(params, session->metadata)));
    std::printf(
        "step  regions  recog.  top-1 object             weight  parts  gt rank  pose err (mm)  "
        "time (ms)  request\n");
    std::fflush(stdout);
    eng.set_progress([&](int step, int) {
      if (auto r = eng.at(step))
        if (const auto* v = dynamic_cast<const parts::PartsStepView*>(r->detail.get()))
          print_parts_line(*r, *v, top);
    });
  }
  if (Status s = eng.start(*session, *db, recognition::Method::parts, params.filter, seed, options); !s)
    return fail(s.error().message);
  const engine::RunSummary summary = eng.wait();
  if (summary.state != engine::RunState::finished) {
    const std::string why = run->error().empty() ? summary.error : run->error();
    std::fprintf(stderr, "haptoscope: run %s%s%s\n", engine::to_string(summary.state),
                 why.empty() ? "" : ": ", why.c_str());
    return summary.state == engine::RunState::failed && !run->error().empty() ? 2 : 1;
  }
  if (!summary.cache_error.empty())
    std::fprintf(stderr, "haptoscope: warning: stored results not used (recomputed): %s\n",
                 summary.cache_error.c_str());
  if (json) {
    nlohmann::ordered_json steps = nlohmann::ordered_json::array();
    for (int k = 0; k < eng.published(); ++k) {
      const auto r = eng.at(k);
      const auto* v = r ? dynamic_cast<const parts::PartsStepView*>(r->detail.get()) : nullptr;
      if (v == nullptr) return fail("run: step " + std::to_string(k) + " has no parts results");
      steps.push_back(parts_step_json_out(*r, *v, top));
    }
    nlohmann::ordered_json j;
    j["session"] = session_path;
    j["method"] = "parts";
    j["params"] = nlohmann::ordered_json::parse(recognition::params_to_json(filter));
    j["params_hash"] = recognition::params_hash(filter);
    j["edges"] = {{"part_edge_max_rise", run->params().regions.edge_max_rise},
                  {"source", parts::to_string(parts::edge_max_rise_source(params, session->metadata))}};
    j["steps"] = std::move(steps);
    if (has_gt && !session->ground_truth.T_world_object.empty())
      j["ground_truth"] = {{"object", session->ground_truth.object},
                           {"T_world_object", matrix_json(session->ground_truth.T_world_object.back())}};
    else
      j["ground_truth"] = nullptr;
    std::printf("%s\n", j.dump(2).c_str());
  }
  if (summary.from_cache) {
    std::fprintf(json ? stderr : stdout,
                 "results: cached in %s (parts, params hash %s); nothing recomputed\n", session_path.c_str(),
                 summary.params_hash.c_str());
  } else if (summary.stored) {
    std::fprintf(json ? stderr : stdout, "results: stored in %s (parts, params hash %s)\n",
                 session_path.c_str(), summary.params_hash.c_str());
  } else {
    std::fprintf(stderr, "haptoscope: warning: results not stored: %s\n", summary.store_error.c_str());
  }
  return 0;
}

}  // namespace haptoscope::app
