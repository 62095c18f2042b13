// haptoscope run SESSION --db DB --method parts: recognition by parts (thesis §9.3, docs/parts.md) over
// a recorded session: per step the regions (cumulative edges) with their status, their part matches
// and the exit strategy, the part-fitting object hypotheses and the request to the explorer. Text per
// step or, with --json, the schema of `run` plus per step "regions" and "request". The results are
// not stored in the session (the engine's results cache holds the whole-object methods only).

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_args.hpp"
#include "app/recognition_args.hpp"
#include "app/run_output.hpp"
#include "core/annotation/annotated_session.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/database/database.hpp"
#include "core/engine/metrics.hpp"
#include "core/parts/parts_session.hpp"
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
  ParsedArgs without_method = *parsed;
  without_method.flags.erase("method");
  if (auto it = without_method.flags.find("set"); it != without_method.flags.end()) {
    // The parts' own names (part_*, parts::set_parts_param) are not recognition parameters.
    std::erase_if(it->second, [](const std::string& a) { return a.rfind("part_", 0) == 0; });
    if (it->second.empty()) without_method.flags.erase(it);
  }
  auto recognition = recognition_args_from(without_method);
  if (!recognition) return fail(recognition.error().message);
  parts::PartsParams params;
  // The region filters' parameters: the parts defaults, then --params / --set on top of them.
  if (parsed->has("params") || parsed->has("set") || parsed->has("no-free-space")) {
    params.filter = recognition->params;
    if (!parsed->has("params")) {  // --set / --no-free-space alone start from the parts defaults
      params.filter = parts::PartsParams{}.filter;
      if (parsed->has("no-free-space")) params.filter.use_free_space = false;
      if (parsed->has("set"))
        for (const std::string& a : parsed->flags.at("set"))
          if (Status s = parts::set_parts_param(params, a); !s) return fail("--set: " + s.error().message);
    }
  }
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
  auto part_db = parts::load_part_database(*db, *db_path);
  if (!part_db) return fail(part_db.error().message);
  const std::uint64_t run_seed = seed.value_or(session->metadata.seed);

  const bool has_gt = session->has_ground_truth;
  int true_object = -1;
  if (has_gt)
    if (auto i = db->find(session->ground_truth.object)) true_object = static_cast<int>(*i);
  const geometry::Cloud no_points;
  const geometry::Cloud& true_points =
      true_object >= 0 ? db->objects[static_cast<std::size_t>(true_object)].model.fine_points : no_points;

  if (!json) {
    std::printf("session %s: %zu steps, ground truth %s\n", session_path.c_str(), session->steps.size(),
                has_gt ? session->ground_truth.object.c_str() : "(none)");
    std::printf("method parts, filter params hash %s, seed %llu, database %s (%zu objects, %zu parts)\n",
                recognition::params_hash(params.filter).c_str(), static_cast<unsigned long long>(run_seed),
                db_path->c_str(), db->objects.size(), part_db->size());
    std::printf(
        "step  regions  recog.  top-1 object             weight  parts  gt rank  pose err (mm)  "
        "time (ms)  request\n");
  }
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  const Status status =
      parts::run_parts_session(*session, *part_db, params, run_seed, [&](const parts::PartsSessionStep& s) {
        const parts::PartsStepOutput& o = s.out;
        // The object hypotheses as a ranked list for the metrics (METHOD.md §11).
        std::vector<recognition::TrackedHypothesis> ranked;
        for (const auto& h : o.objects) {
          recognition::TrackedHypothesis t;
          t.hypothesis.object = h.object;
          t.hypothesis.T_world_object = h.T_world_object;
          t.hypothesis.evaluation.weight = h.weight;
          ranked.push_back(std::move(t));
        }
        std::optional<engine::GroundTruthMetrics> metrics;
        const auto k = static_cast<std::size_t>(s.step);
        if (has_gt && !session->ground_truth.T_world_object.empty())
          metrics = engine::step_metrics(
              ranked, true_object, true_points,
              session->ground_truth
                  .T_world_object[std::min(k, session->ground_truth.T_world_object.size() - 1)]);
        int alive = 0, recognised = 0;
        for (const auto& r : o.regions)
          if (r.status != parts::RegionStatus::deleted) {
            ++alive;
            recognised += r.exit.recognised ? 1 : 0;
          }
        const double time_ms = s.mapping_ms + o.times.total_ms;
        if (!json) {
          char rank[16] = "-", error[32] = "-", weight[32] = "-";
          std::string object = "(none)";
          std::size_t nparts = 0;
          if (!o.objects.empty()) {
            object = db->objects[static_cast<std::size_t>(o.objects.front().object)].info.name;
            std::snprintf(weight, sizeof weight, "%.4g", o.objects.front().weight);
            nparts = o.objects.front().parts.size();
          }
          if (metrics) {
            if (metrics->true_rank >= 0)
              std::snprintf(rank, sizeof rank, "%d", metrics->true_rank + 1);
            else
              std::snprintf(rank, sizeof rank, "none");
            std::snprintf(error, sizeof error, "%.2f%s", 1000.0 * metrics->pose_error_m,
                          metrics->correct ? "" : "*");
          }
          std::printf("%4d  %7d  %6d  %-24s %6s  %5zu  %7s  %13s  %9.1f  %s\n", s.step, alive, recognised,
                      object.c_str(), weight, nparts, rank, error, time_ms, request_text(o.request).c_str());
          const int extra = top < 0 ? 0 : std::min<int>(top, static_cast<int>(o.objects.size()));
          for (int i = 0; i < extra; ++i) {
            const auto& h = o.objects[static_cast<std::size_t>(i)];
            std::printf("        #%-3d %-24s weight %-10.4g parts %zu\n", i + 1,
                        db->objects[static_cast<std::size_t>(h.object)].info.name.c_str(), h.weight,
                        h.parts.size());
          }
          std::fflush(stdout);
          return;
        }
        nlohmann::ordered_json j;
        j["step"] = s.step;
        j["time_ms"] = time_ms;
        j["valid"] = s.valid;
        nlohmann::ordered_json hyps = nlohmann::ordered_json::array();
        const std::size_t n =
            top < 0 ? o.objects.size() : std::min(o.objects.size(), static_cast<std::size_t>(top));
        for (std::size_t i = 0; i < n; ++i) {
          const auto& h = o.objects[i];
          nlohmann::ordered_json fitted = nlohmann::ordered_json::array();
          for (const auto& p : h.parts) {
            const auto& region = o.fitting_input[static_cast<std::size_t>(p.region)];
            const auto& m = region.matches[static_cast<std::size_t>(p.match)];
            fitted.push_back({{"region", region.region},
                              {"part", part_db->info[static_cast<std::size_t>(m.part)].name},
                              {"errors", p.errors}});
          }
          hyps.push_back({{"rank", static_cast<int>(i) + 1},
                          {"id", static_cast<int>(i)},  // part-fitting hypotheses are per step
                          {"object", db->objects[static_cast<std::size_t>(h.object)].info.name},
                          {"weight", h.weight},
                          {"T_world_object", matrix_json(h.T_world_object)},
                          {"origin", "part-fitting"},
                          {"parts", std::move(fitted)}});
        }
        j["hypotheses"] = std::move(hyps);
        nlohmann::ordered_json regions = nlohmann::ordered_json::array();
        for (const auto& r : o.regions) {
          nlohmann::ordered_json matches = nlohmann::ordered_json::array();
          for (std::size_t i = 0; i < r.matches.size() && i < 5; ++i) {
            const auto& m = r.matches[i];
            const auto& info = part_db->info[static_cast<std::size_t>(m.part)];
            matches.push_back({{"rank", static_cast<int>(i) + 1},
                               {"part", info.name},
                               {"object", db->objects[static_cast<std::size_t>(info.object)].info.name},
                               {"part_index", info.part_index},
                               {"weight", m.weight},
                               {"T_world_part", matrix_json(m.T_world_part)}});
          }
          regions.push_back({{"id", r.id},
                             {"status", parts::to_string(r.status)},
                             {"points", r.points},
                             {"merged_from", r.merged_from},
                             {"merged_into", r.merged_into},
                             {"evolved", r.evolved},
                             {"overlap", r.exit.overlap},
                             {"quality", r.exit.quality},
                             {"recognised", r.exit.recognised},
                             {"matches", std::move(matches)}});
        }
        j["regions"] = std::move(regions);
        j["request"] = o.request ? nlohmann::ordered_json(exploration::format_request(*o.request))
                                 : nlohmann::ordered_json(nullptr);
        j["times_ms"] = {{"mapping", s.mapping_ms},
                         {"regions", o.times.regions_ms},
                         {"filters", o.times.filters_ms},
                         {"fitting", o.times.fitting_ms}};
        if (metrics)
          j["metrics"] = {{"true_rank", metrics->true_rank},
                          {"correct", metrics->correct},
                          {"pose_error_m", metrics->pose_error_m}};
        steps.push_back(std::move(j));
      });
  if (!status) return fail(status.error().message);
  if (json) {
    nlohmann::ordered_json j;
    j["session"] = session_path;
    j["method"] = "parts";
    j["params"] = nlohmann::ordered_json::parse(recognition::params_to_json(params.filter));
    j["params_hash"] = recognition::params_hash(params.filter);
    j["steps"] = std::move(steps);
    if (has_gt && !session->ground_truth.T_world_object.empty())
      j["ground_truth"] = {{"object", session->ground_truth.object},
                           {"T_world_object", matrix_json(session->ground_truth.T_world_object.back())}};
    else
      j["ground_truth"] = nullptr;
    std::printf("%s\n", j.dump(2).c_str());
  }
  return 0;
}

}  // namespace haptoscope::app
