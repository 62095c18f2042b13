// Recognition rate with the cumulative cloud's features (the default) and with Tactile-Image features
// (`--set tactile_image_features=1`, thesis §9.1) on the same sessions, for one method, in one run:
// both go through the engine exactly as `haptoscope eval` runs them (core/eval run_sessions; results
// stored in each session under the parameter hash, so `haptoscope eval --set tactile_image_features=1`
// is served from that cache afterwards). Prints per step the rate both ways, and over all steps the
// mean rate, the correct (run, step) pairs both ways and their ratio (Tactile Images / cloud).
//
//   bench_tactile_feature_rate --db DB [--method M] [--jobs N] SESSION...

#include <cstdio>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/eval/aggregate.hpp"
#include "core/eval/eval_runner.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_tactile_feature_rate";

std::vector<eval::StepAggregate> run(const std::vector<std::string>& paths, const database::Database& db,
                                     recognition::Method method, bool tactile, int jobs) {
  recognition::RecognitionParams params;
  params.tactile_image_features = tactile;
  auto outcomes = eval::run_sessions(paths, db, method, params, jobs);
  if (!outcomes) bench::die(kTool, outcomes.error().message);
  std::vector<eval::RunRecord> runs;
  for (const eval::SessionOutcome& o : *outcomes) runs.push_back(o.record);
  return eval::aggregate_runs(runs);
}

}  // namespace

int main(int argc, char** argv) {
  // --method is a name: take it out before the numeric options.
  std::string method_name;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--method" && i + 1 < argc) {
      method_name = argv[++i];
      continue;
    }
    rest.push_back(argv[i]);
  }
  const bench::BenchArgs args = bench::parse_bench_args(
      static_cast<int>(rest.size()), rest.data(), kTool,
      "bench_tactile_feature_rate --db DB [--method M] [--jobs N] SESSION...", {{"jobs", 2}});
  auto db = database::load_database(args.db);
  if (!db) bench::die(kTool, db.error().message);
  auto checked = eval::check_sessions(args.sessions, *db);
  if (!checked) bench::die(kTool, checked.error().message);
  std::optional<recognition::Method> requested;
  if (!method_name.empty()) {
    recognition::Method m{};
    if (!recognition::parse_method(method_name, m)) bench::die(kTool, "unknown method " + method_name);
    requested = m;
  }
  auto method = eval::resolve_method(*checked, requested);
  if (!method) bench::die(kTool, method.error().message);
  const int jobs = args.integer("jobs");
  const auto cloud = run(args.sessions, *db, *method, false, jobs);
  const auto tactile = run(args.sessions, *db, *method, true, jobs);
  std::printf("method %s, %zu sessions\n%5s %5s %12s %12s\n", recognition::to_string(*method),
              args.sessions.size(), "step", "runs", "rate PC_cum", "rate TI");
  int correct_cloud = 0, correct_tactile = 0, pairs = 0;
  for (std::size_t t = 0; t < cloud.size() && t < tactile.size(); ++t) {
    std::printf("%5d %5d %11.0f%% %11.0f%%\n", cloud[t].step, cloud[t].runs,
                100.0 * cloud[t].recognition_rate, 100.0 * tactile[t].recognition_rate);
    correct_cloud += cloud[t].correct_runs;
    correct_tactile += tactile[t].correct_runs;
    pairs += cloud[t].runs;
  }
  const double n = pairs > 0 ? static_cast<double>(pairs) : 1.0;
  std::printf(
      "all steps: correct (run, step) %d vs %d of %d; mean rate PC_cum %.1f %%, Tactile Images %.1f %%; "
      "ratio "
      "TI / PC_cum %.2f\n",
      correct_cloud, correct_tactile, pairs, 100.0 * correct_cloud / n, 100.0 * correct_tactile / n,
      correct_cloud > 0 ? static_cast<double>(correct_tactile) / correct_cloud : 0.0);
  if (!cloud.empty() && !tactile.empty())
    std::printf("last step %d: PC_cum %.0f %%, Tactile Images %.0f %%\n", cloud.back().step,
                100.0 * cloud.back().recognition_rate, 100.0 * tactile.back().recognition_rate);
  return 0;
}
