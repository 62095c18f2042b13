#include "app/run_output.hpp"

#include <string>

#include "app/recognition_args.hpp"

namespace haptoscope::app {

std::vector<FlagSpec> run_output_flag_specs(const char* top_help) {
  return {
      {"top", true, top_help},
      {"seed", true, "S: random seed (default: the session's seed)"},
      {"json", false, "print one JSON object instead of text"},
      {"help", false, "this text"},
  };
}

std::vector<FlagSpec> run_flag_specs(const char* db_help, const char* top_help) {
  std::vector<FlagSpec> flags = {{"db", true, db_help}};
  for (const FlagSpec& f : recognition_flag_specs()) flags.push_back(f);
  for (const FlagSpec& f : run_output_flag_specs(top_help)) flags.push_back(f);
  return flags;
}

Result<RunOutputArgs> run_output_args_from(const ParsedArgs& a) {
  RunOutputArgs r;
  if (auto t = a.get("top")) {
    auto v = parse_integer(*t, "top");
    if (!v) return v.error();
    if (*v < 1 || *v > 100000) return Error{"--top: expected 1..100000, got " + *t};
    r.top = static_cast<int>(*v);
  }
  if (auto s = a.get("seed")) {
    auto v = parse_integer(*s, "seed");
    if (!v) return v.error();
    if (*v < 0) return Error{"--seed: expected a non-negative integer, got " + *s};
    r.seed = static_cast<std::uint64_t>(*v);
  }
  r.json = a.has("json");
  return r;
}

nlohmann::ordered_json matrix_json(const geometry::Pose& T) {
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  for (double v : geometry::to_row_major(T)) m.push_back(v);
  return m;
}

}  // namespace haptoscope::app
