#include "core/eval/eval_report.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace haptoscope::eval {
namespace {

using nlohmann::ordered_json;

// Field access with errors naming the file and the JSON path.
struct Reader {
  const std::string& file;

  Error bad(const std::string& where, const std::string& what) const { return make_error(file, where, what); }

  Result<const ordered_json*> field(const ordered_json& obj, const std::string& where, const char* key,
                                    ordered_json::value_t type) const {
    if (!obj.is_object()) return bad(where, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) return bad(where, std::string("missing field \"") + key + "\"");
    const bool number = type == ordered_json::value_t::number_float;
    const bool integer = type == ordered_json::value_t::number_integer;
    const bool fits = number ? it->is_number() : integer ? it->is_number_integer() : it->type() == type;
    if (!fits) {
      const char* expected = number                                   ? "a number"
                             : integer                                ? "an integer"
                             : type == ordered_json::value_t::string  ? "a string"
                             : type == ordered_json::value_t::boolean ? "true or false"
                             : type == ordered_json::value_t::array   ? "an array"
                                                                      : "an object";
      return bad(where, std::string("field \"") + key + "\": expected " + expected);
    }
    return &*it;
  }
  Result<double> number(const ordered_json& o, const std::string& where, const char* key) const {
    auto f = field(o, where, key, ordered_json::value_t::number_float);
    if (!f) return f.error();
    return (*f)->get<double>();
  }
  Result<long long> integer(const ordered_json& o, const std::string& where, const char* key) const {
    auto f = field(o, where, key, ordered_json::value_t::number_integer);
    if (!f) return f.error();
    return (*f)->get<long long>();
  }
  Result<std::string> string(const ordered_json& o, const std::string& where, const char* key) const {
    auto f = field(o, where, key, ordered_json::value_t::string);
    if (!f) return f.error();
    return (*f)->get<std::string>();
  }
};

#define HAPTOSCOPE_TRY(var, expr) \
  auto var##_r = (expr);          \
  if (!var##_r) return var##_r.error();

Result<RunRecord> run_from_json(const Reader& rd, const ordered_json& j, const std::string& where) {
  RunRecord r;
  HAPTOSCOPE_TRY(session, rd.string(j, where, "session"));
  HAPTOSCOPE_TRY(object, rd.string(j, where, "object"));
  HAPTOSCOPE_TRY(steps, rd.field(j, where, "steps", ordered_json::value_t::array));
  r.session = *session_r;
  r.object = *object_r;
  for (std::size_t k = 0; k < (*steps_r)->size(); ++k) {
    const ordered_json& s = (**steps_r)[k];
    const std::string at = where + ".steps[" + std::to_string(k) + "]";
    RunStep st;
    HAPTOSCOPE_TRY(step, rd.integer(s, at, "step"));
    if (*step_r != static_cast<long long>(k))
      return rd.bad(at, "field \"step\": expected " + std::to_string(k) + " (steps in order), got " +
                            std::to_string(*step_r));
    HAPTOSCOPE_TRY(correct, rd.field(s, at, "correct", ordered_json::value_t::boolean));
    HAPTOSCOPE_TRY(rank, rd.integer(s, at, "true_rank"));
    HAPTOSCOPE_TRY(pose, rd.number(s, at, "pose_error_m"));
    HAPTOSCOPE_TRY(position, rd.number(s, at, "position_error_m"));
    HAPTOSCOPE_TRY(orientation, rd.number(s, at, "orientation_error_rad"));
    HAPTOSCOPE_TRY(time, rd.number(s, at, "time_ms"));
    st.step = static_cast<int>(k);
    st.correct = (*correct_r)->get<bool>();
    st.true_rank = static_cast<int>(*rank_r);
    st.pose_error_m = *pose_r;
    st.position_error_m = *position_r;
    st.orientation_error_rad = *orientation_r;
    st.time_ms = *time_r;
    // Added later: a report without it takes the pose error (ADD-S never exceeds it).
    st.symmetric_pose_error_m = st.pose_error_m;
    if (s.is_object() && s.contains("symmetric_pose_error_m")) {
      HAPTOSCOPE_TRY(symmetric, rd.number(s, at, "symmetric_pose_error_m"));
      st.symmetric_pose_error_m = *symmetric_r;
    }
    // Recognition by parts (part_rate.hpp): all four or none.
    if (s.is_object() && s.contains("part_correct")) {
      HAPTOSCOPE_TRY(part_correct, rd.field(s, at, "part_correct", ordered_json::value_t::boolean));
      HAPTOSCOPE_TRY(part_id, rd.field(s, at, "part_id_correct", ordered_json::value_t::boolean));
      HAPTOSCOPE_TRY(part_rank, rd.integer(s, at, "part_rank"));
      HAPTOSCOPE_TRY(part_pose, rd.number(s, at, "part_pose_error_m"));
      PartStepMetrics part;
      part.correct = (*part_correct_r)->get<bool>();
      part.id_correct = (*part_id_r)->get<bool>();
      part.rank = static_cast<int>(*part_rank_r);
      part.pose_error_m = *part_pose_r;
      st.part = part;
    }
    r.steps.push_back(st);
  }
  return r;
}

std::string describe(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

}  // namespace

std::string sessions_hash(const std::vector<std::string>& paths) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  const auto mix = [&](unsigned char c) {
    h ^= c;
    h *= 1099511628211ull;
  };
  for (const std::string& p : paths) {
    for (char c : p) mix(static_cast<unsigned char>(c));
    mix('\n');
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<RunRecord> records_of(const EvalReport& report) {
  std::vector<RunRecord> out;
  out.reserve(report.runs.size());
  for (const PositionedRun& p : report.runs) out.push_back(p.run);
  return out;
}

bool has_part_metrics(const EvalReport& report) {
  for (const PositionedRun& p : report.runs)
    for (const RunStep& s : p.run.steps)
      if (s.part) return true;
  return false;
}

std::string report_to_json(const EvalReport& report) {
  ordered_json j;
  j["runs"] = report.runs.size();
  const bool parts = has_part_metrics(report);
  ordered_json per_step = ordered_json::array();
  for (const StepAggregate& a : aggregate_runs(records_of(report))) {
    per_step.push_back({{"step", a.step},
                        {"recognition_rate", a.recognition_rate},
                        {"pose_error_m", a.pose_error_m},
                        {"pose_error_ci95_m", a.pose_error_ci95_m},
                        {"position_error_m", a.position_error_m},
                        {"orientation_error_rad", a.orientation_error_rad},
                        {"time_ms", a.time_ms},
                        {"runs", a.runs},
                        {"correct_runs", a.correct_runs},
                        {"symmetric_pose_error_m", a.symmetric_pose_error_m},
                        {"symmetric_pose_error_ci95_m", a.symmetric_pose_error_ci95_m}});
    if (parts) {
      ordered_json& o = per_step.back();
      o["part_recognition_rate"] = a.part_recognition_rate;
      o["part_correct_runs"] = a.part_correct_runs;
      o["part_id_rate"] = a.part_id_rate;
      o["part_pose_error_m"] = a.part_pose_error_m;
    }
  }
  j["per_step"] = std::move(per_step);
  const EvalHeader& h = report.header;
  j["method"] = h.method;
  j["params_hash"] = h.params_hash;
  j["params"] = h.params_json.empty() ? ordered_json::object() : ordered_json::parse(h.params_json);
  j["database"] = {{"content_hash", h.database_hash}};
  j["sessions"] = {{"total", h.sessions_total}, {"hash", h.sessions_hash}};
  j["shard"] = {{"index", report.shard.index}, {"count", report.shard.count}};
  ordered_json detail = ordered_json::array();
  for (const PositionedRun& p : report.runs) {
    ordered_json steps = ordered_json::array();
    for (const RunStep& s : p.run.steps) {
      steps.push_back({{"step", s.step},
                       {"correct", s.correct},
                       {"true_rank", s.true_rank},
                       {"pose_error_m", s.pose_error_m},
                       {"position_error_m", s.position_error_m},
                       {"orientation_error_rad", s.orientation_error_rad},
                       {"time_ms", s.time_ms},
                       {"symmetric_pose_error_m", s.symmetric_pose_error_m}});
      if (s.part) {
        ordered_json& o = steps.back();
        o["part_correct"] = s.part->correct;
        o["part_id_correct"] = s.part->id_correct;
        o["part_rank"] = s.part->rank;
        o["part_pose_error_m"] = s.part->pose_error_m;
      }
    }
    detail.push_back(
        {{"position", p.position}, {"session", p.run.session}, {"object", p.run.object}, {"steps", steps}});
  }
  j["runs_detail"] = std::move(detail);
  if (parts)
    j["part_definition"] = {{"top_k", kPartTopK},
                            {"pose_tolerance_m", kPartPoseTolerance},
                            {"pose_error", "ADD-S of the part (dense points), bounded at 0.04 m"}};
  return j.dump(2);
}

Result<EvalReport> report_from_json(const std::string& text, const std::string& file) {
  const ordered_json j = ordered_json::parse(text, nullptr, false);
  if (j.is_discarded())
    return make_error(file, "", "not valid JSON (expected the output of haptoscope eval --json)");
  const Reader rd{file};
  EvalReport r;
  HAPTOSCOPE_TRY(method, rd.string(j, "", "method"));
  HAPTOSCOPE_TRY(params_hash, rd.string(j, "", "params_hash"));
  HAPTOSCOPE_TRY(params, rd.field(j, "", "params", ordered_json::value_t::object));
  HAPTOSCOPE_TRY(database, rd.field(j, "", "database", ordered_json::value_t::object));
  HAPTOSCOPE_TRY(db_hash, rd.string(**database_r, "database", "content_hash"));
  HAPTOSCOPE_TRY(sessions, rd.field(j, "", "sessions", ordered_json::value_t::object));
  HAPTOSCOPE_TRY(total, rd.integer(**sessions_r, "sessions", "total"));
  HAPTOSCOPE_TRY(list_hash, rd.string(**sessions_r, "sessions", "hash"));
  HAPTOSCOPE_TRY(shard, rd.field(j, "", "shard", ordered_json::value_t::object));
  HAPTOSCOPE_TRY(index, rd.integer(**shard_r, "shard", "index"));
  HAPTOSCOPE_TRY(count, rd.integer(**shard_r, "shard", "count"));
  HAPTOSCOPE_TRY(detail, rd.field(j, "", "runs_detail", ordered_json::value_t::array));
  if (*total_r < 0) return rd.bad("sessions", "field \"total\": expected >= 0");
  if (*count_r < 1 || *index_r < 1 || *index_r > *count_r)
    return rd.bad("shard", "expected 1 <= index <= count, got " + std::to_string(*index_r) + "/" +
                               std::to_string(*count_r));
  r.header = {
      *method_r,   *params_hash_r, (*params_r)->dump(), *db_hash_r, static_cast<std::size_t>(*total_r),
      *list_hash_r};
  r.shard = {static_cast<int>(*index_r), static_cast<int>(*count_r)};
  long long previous = -1;
  for (std::size_t i = 0; i < (*detail_r)->size(); ++i) {
    const ordered_json& item = (**detail_r)[i];
    const std::string where = "runs_detail[" + std::to_string(i) + "]";
    HAPTOSCOPE_TRY(position, rd.integer(item, where, "position"));
    if (*position_r <= previous || *position_r >= *total_r)
      return rd.bad(where, "field \"position\": expected ascending positions in [0, " +
                               std::to_string(*total_r) + "), got " + std::to_string(*position_r));
    previous = *position_r;
    HAPTOSCOPE_TRY(run, run_from_json(rd, item, where));
    r.runs.push_back({static_cast<std::size_t>(*position_r), std::move(*run_r)});
  }
  return r;
}

Result<EvalReport> read_report(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return make_error(path, "", "cannot open the file (expected the output of haptoscope eval --json)");
  std::stringstream ss;
  ss << in.rdbuf();
  return report_from_json(ss.str(), path);
}

Result<EvalReport> merge_reports(const std::vector<std::pair<std::string, EvalReport>>& shards) {
  if (shards.empty()) return Error{"eval --merge: give at least one SHARD.json"};
  const auto& [first_file, first] = shards.front();
  const int count = first.shard.count;
  std::map<int, std::string> seen;  // shard index -> file
  const auto differs = [&](const std::string& file, const char* what, const std::string& theirs,
                           const std::string& ours) {
    return make_error(file, "",
                      std::string(what) + " \"" + theirs + "\" differs from \"" + ours + "\" in " +
                          first_file + ": shards of different evaluations cannot be merged");
  };
  for (const auto& [file, r] : shards) {
    const EvalHeader& h = r.header;
    if (h.method != first.header.method) return differs(file, "method", h.method, first.header.method);
    if (h.params_hash != first.header.params_hash)
      return differs(file, "params_hash", h.params_hash, first.header.params_hash);
    if (h.database_hash != first.header.database_hash)
      return differs(file, "database content hash", h.database_hash, first.header.database_hash);
    if (h.sessions_total != first.header.sessions_total || h.sessions_hash != first.header.sessions_hash)
      return differs(file, "session list (total, hash)",
                     std::to_string(h.sessions_total) + ", " + h.sessions_hash,
                     std::to_string(first.header.sessions_total) + ", " + first.header.sessions_hash);
    if (r.shard.count != count)
      return differs(file, "shard count", std::to_string(r.shard.count), std::to_string(count));
    if (auto it = seen.find(r.shard.index); it != seen.end())
      return make_error(file, "", "shard " + describe(r.shard) + " is also given as " + it->second);
    seen[r.shard.index] = file;
    const std::vector<std::size_t> expected = shard_positions(h.sessions_total, r.shard);
    if (r.runs.size() != expected.size())
      return make_error(file, "",
                        "shard " + describe(r.shard) + " of " + std::to_string(h.sessions_total) +
                            " sessions should hold " + std::to_string(expected.size()) + " runs, holds " +
                            std::to_string(r.runs.size()));
    for (std::size_t i = 0; i < expected.size(); ++i)
      if (r.runs[i].position != expected[i])
        return make_error(file, "runs_detail[" + std::to_string(i) + "]",
                          "position " + std::to_string(r.runs[i].position) + " does not belong to shard " +
                              describe(r.shard) + " (expected " + std::to_string(expected[i]) + ")");
  }
  for (int i = 1; i <= count; ++i)
    if (!seen.count(i))
      return Error{"eval --merge: shard " + std::to_string(i) + "/" + std::to_string(count) +
                   " is missing (given: " + std::to_string(seen.size()) + " of " + std::to_string(count) +
                   ")"};

  EvalReport merged;
  merged.header = first.header;
  merged.shard = Shard{};
  for (const auto& [file, r] : shards) merged.runs.insert(merged.runs.end(), r.runs.begin(), r.runs.end());
  std::sort(merged.runs.begin(), merged.runs.end(),
            [](const PositionedRun& a, const PositionedRun& b) { return a.position < b.position; });
  return merged;
}

std::string aggregates_csv(const std::vector<StepAggregate>& aggregates) {
  bool parts = false;
  for (const StepAggregate& a : aggregates) parts = parts || a.part_runs > 0;
  std::string out =
      "step,runs,correct_runs,recognition_rate,pose_error_m,pose_error_ci95_m,position_error_m,"
      "orientation_error_rad,time_ms,symmetric_pose_error_m,symmetric_pose_error_ci95_m";
  out += parts ? ",part_recognition_rate,part_correct_runs,part_id_rate,part_pose_error_m\n" : "\n";
  char line[512];
  for (const StepAggregate& a : aggregates) {
    std::snprintf(line, sizeof(line), "%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", a.step, a.runs,
                  a.correct_runs, a.recognition_rate, a.pose_error_m, a.pose_error_ci95_m, a.position_error_m,
                  a.orientation_error_rad, a.time_ms, a.symmetric_pose_error_m,
                  a.symmetric_pose_error_ci95_m);
    out += line;
    if (parts) {
      std::snprintf(line, sizeof(line), ",%.9g,%d,%.9g,%.9g", a.part_recognition_rate, a.part_correct_runs,
                    a.part_id_rate, a.part_pose_error_m);
      out += line;
    }
    out += "\n";
  }
  return out;
}

}  // namespace haptoscope::eval
