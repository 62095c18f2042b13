#include "core/session/results_store.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/session/session_limits.hpp"
#include "core/session/untrusted_open.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::session {
namespace {

using nlohmann::json;
using storage::Statement;

constexpr const char* kStepFormat = "haptoscope.results.step.v1";
constexpr const char* kRunFormat = "haptoscope.results.run.v1";
constexpr int kRunRow = -1;                          // FORMAT.md: step -1 = the whole run
constexpr std::size_t kMaxPayloadBytes = 16u << 20;  // per row, checked before reading the value
constexpr std::size_t kMaxResultRows = 100001;       // steps limit + the run row

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// JSON has no inf/NaN: non-finite values are written as null and read back as NaN.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json matrix(const std::array<double, 16>& m) {
  json a = json::array();
  for (double v : m) a.push_back(number(v));
  return a;
}

// Field readers: false with `what` set when the field is missing or has the wrong type.
struct Reader {
  std::string what;

  bool fail(const std::string& field, const std::string& expected) {
    if (what.empty()) what = field + ": expected " + expected;
    return false;
  }
  bool get(const json& o, const char* key, double& out) {
    auto it = o.find(key);
    if (it == o.end()) return fail(key, "a number (missing)");
    if (it->is_null()) {
      out = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    if (!it->is_number()) return fail(key, "a number");
    out = it->get<double>();
    return true;
  }
  bool get(const json& o, const char* key, int& out) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_number_integer()) return fail(key, "an integer");
    const auto v = it->get<std::int64_t>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      return fail(key, "an integer in int range");
    out = static_cast<int>(v);
    return true;
  }
  bool get(const json& o, const char* key, std::int64_t& out) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_number_integer()) return fail(key, "an integer");
    out = it->get<std::int64_t>();
    return true;
  }
  bool get(const json& o, const char* key, bool& out) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_boolean()) return fail(key, "true or false");
    out = it->get<bool>();
    return true;
  }
  bool get(const json& o, const char* key, std::string& out) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_string()) return fail(key, "a string");
    out = it->get<std::string>();
    return true;
  }
  bool get(const json& o, const char* key, std::array<double, 16>& out) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_array() || it->size() != 16) return fail(key, "an array of 16 numbers");
    for (std::size_t i = 0; i < 16; ++i) {
      const json& v = (*it)[i];
      if (v.is_null()) {
        out[i] = std::numeric_limits<double>::quiet_NaN();
      } else if (v.is_number()) {
        out[i] = v.get<double>();
      } else {
        return fail(key, "an array of 16 numbers");
      }
    }
    return true;
  }
};

const char* sqlite_type_name(int type) {
  switch (type) {
    case SQLITE_INTEGER:
      return "INTEGER";
    case SQLITE_FLOAT:
      return "REAL";
    case SQLITE_TEXT:
      return "TEXT";
    case SQLITE_BLOB:
      return "BLOB";
    default:
      return "NULL";
  }
}

std::string column_text(sqlite3_stmt* stmt, int column) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt, column));
  const int n = sqlite3_column_bytes(stmt, column);
  return p == nullptr ? std::string() : std::string(p, static_cast<std::size_t>(n));
}

std::string run_row_json(const StoredRun& run) {
  json j;
  j["format"] = kRunFormat;
  j["steps"] = run.steps.size();
  j["seed"] = std::to_string(run.seed);  // a string: 64-bit seeds exceed a double's exact range
  j["database"] = run.database;
  if (!run.annotations.empty()) j["annotations"] = run.annotations;
  if (!run.revision.empty()) j["revision"] = run.revision;
  return j.dump();
}

}  // namespace

std::string step_payload_json(const StoredStep& step) {
  json j;
  j["format"] = kStepFormat;
  j["step"] = step.step;
  j["valid"] = step.valid;
  j["time_ms"] = number(step.time_ms);
  j["stages_ms"] = {{"mapping", number(step.stages.mapping_ms)},
                    {"features", number(step.stages.features_ms)},
                    {"pruning", number(step.stages.pruning_ms)},
                    {"ransac", number(step.stages.ransac_ms)},
                    {"icp", number(step.stages.icp_ms)},
                    {"evaluation", number(step.stages.evaluation_ms)},
                    {"free_space", number(step.stages.free_space_ms)}};
  json hyps = json::array();
  for (const StoredHypothesis& h : step.hypotheses) {
    json o;
    o["rank"] = h.rank;
    o["id"] = h.id;
    o["object"] = h.object;
    o["weight"] = number(h.weight);
    o["wt_cont"] = number(h.wt_cont);
    o["wt_free"] = number(h.wt_free);
    o["log_weight"] = number(h.log_weight);
    o["T_world_object"] = matrix(h.T_world_object);
    o["origin"] = h.origin;
    o["origin_step"] = h.origin_step;
    o["icp_correction"] = matrix(h.icp_correction);
    hyps.push_back(std::move(o));
  }
  j["hypotheses"] = std::move(hyps);
  if (!step.detail_json.empty()) {
    json detail = json::parse(step.detail_json, nullptr, false);
    j["detail"] = detail.is_object() ? std::move(detail) : json(step.detail_json);  // read back as an error
  }
  return j.dump();
}

Result<StoredStep> parse_step_payload(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error{"payload is not valid JSON"};
  if (!j.is_object()) return Error{"payload: expected a JSON object"};
  Reader r;
  std::string format;
  if (!r.get(j, "format", format)) return Error{"payload: " + r.what};
  if (format != kStepFormat) return Error{"payload: format \"" + format + "\", expected " + kStepFormat};
  StoredStep s;
  bool ok = r.get(j, "step", s.step) && r.get(j, "valid", s.valid) && r.get(j, "time_ms", s.time_ms);
  if (!ok) return Error{"payload: " + r.what};
  auto stages = j.find("stages_ms");
  if (stages == j.end() || !stages->is_object()) return Error{"payload: stages_ms: expected an object"};
  ok = r.get(*stages, "mapping", s.stages.mapping_ms) && r.get(*stages, "features", s.stages.features_ms) &&
       r.get(*stages, "pruning", s.stages.pruning_ms) && r.get(*stages, "ransac", s.stages.ransac_ms) &&
       r.get(*stages, "icp", s.stages.icp_ms) && r.get(*stages, "evaluation", s.stages.evaluation_ms) &&
       r.get(*stages, "free_space", s.stages.free_space_ms);
  if (!ok) return Error{"payload: stages_ms." + r.what};
  auto hyps = j.find("hypotheses");
  if (hyps == j.end() || !hyps->is_array()) return Error{"payload: hypotheses: expected an array"};
  for (std::size_t i = 0; i < hyps->size(); ++i) {
    const json& o = (*hyps)[i];
    const std::string where = "payload: hypotheses[" + std::to_string(i) + "]";
    if (!o.is_object()) return Error{where + ": expected an object"};
    StoredHypothesis h;
    ok = r.get(o, "rank", h.rank) && r.get(o, "id", h.id) && r.get(o, "object", h.object) &&
         r.get(o, "weight", h.weight) && r.get(o, "wt_cont", h.wt_cont) && r.get(o, "wt_free", h.wt_free) &&
         r.get(o, "log_weight", h.log_weight) && r.get(o, "T_world_object", h.T_world_object) &&
         r.get(o, "origin", h.origin) && r.get(o, "origin_step", h.origin_step) &&
         r.get(o, "icp_correction", h.icp_correction);
    if (!ok) return Error{where + "." + r.what};
    if (h.origin != "ransac" && h.origin != "evolved" && h.origin != "part-fitting")
      return Error{where + ".origin: expected \"ransac\", \"evolved\" or \"part-fitting\", got \"" +
                   h.origin + "\""};
    s.hypotheses.push_back(std::move(h));
  }
  if (auto detail = j.find("detail"); detail != j.end()) {  // optional (engine::MethodExtension)
    if (!detail->is_object()) return Error{"payload: detail: expected an object"};
    s.detail_json = detail->dump();
  }
  return s;
}

Status store_results(const std::string& session_path, const StoredRun& run) {
  for (std::size_t k = 0; k < run.steps.size(); ++k)
    if (run.steps[k].step != static_cast<int>(k))
      return make_error(session_path, "results", "steps must be numbered 0, 1, ... in order");
  auto opened = detail::open_untrusted_writable(session_path);
  if (!opened) return opened.error();
  sqlite3* db = opened->db.get();
  const auto sql_error = [&](const std::string& what) {
    const int code = sqlite3_extended_errcode(db);
    std::string message = what + ": " + storage::last_error(db);
    if ((code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED)
      message = "the session is locked by another process (still busy after 2 s); results not stored";
    else if ((code & 0xff) == SQLITE_READONLY)
      message = "read-only file or directory: results cannot be stored";
    return make_error(session_path, "results", message);
  };
  if (std::string err = storage::exec(db, "BEGIN IMMEDIATE"); !err.empty()) return sql_error("cannot begin");
  Statement del(db, "DELETE FROM results WHERE method = ?1 AND params_hash = ?2");
  Statement ins(db,
                "INSERT INTO results(method, params_hash, params_json, step, payload, created_utc) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  const auto rollback = [&](const std::string& what) {
    Error e = sql_error(what);
    (void)storage::exec(db, "ROLLBACK");
    return e;
  };
  if (!del.valid() || !ins.valid()) return rollback("cannot prepare");
  del.bind_text(1, run.method);
  del.bind_text(2, run.params_hash);
  if (del.step() != SQLITE_DONE) return rollback("cannot replace the earlier run");
  const std::string created = utc_now();
  const auto insert = [&](int step, const std::string& payload) {
    ins.reset();  // also clears the bindings
    ins.bind_text(1, run.method);
    ins.bind_text(2, run.params_hash);
    ins.bind_text(3, run.params_json);
    ins.bind_int64(4, step);
    ins.bind_text(5, payload);
    ins.bind_text(6, created);
    return ins.step() == SQLITE_DONE;
  };
  if (!insert(kRunRow, run_row_json(run))) return rollback("cannot write the run row");
  for (const StoredStep& s : run.steps)
    if (!insert(s.step, step_payload_json(s))) return rollback("cannot write step " + std::to_string(s.step));
  if (std::string err = storage::exec(db, "COMMIT"); !err.empty()) return rollback("cannot commit");
  return ok_status();
}

Result<std::optional<StoredRun>> load_results(const std::string& session_path, const std::string& method,
                                              const std::string& params_hash) {
  auto opened = detail::open_untrusted(session_path);
  if (!opened) return opened.error();
  sqlite3* db = opened->db.get();
  Statement q(db,
              "SELECT step, params_json, typeof(payload), length(CAST(payload AS BLOB)) FROM results "
              "WHERE method = ?1 AND params_hash = ?2 ORDER BY step");
  Statement payload_q(db, "SELECT payload FROM results WHERE method = ?1 AND params_hash = ?2 AND step = ?3");
  if (!q.valid() || !payload_q.valid())
    return make_error(session_path, "results",
                      "cannot query: " + (q.valid() ? payload_q.error() : q.error()));
  if (std::string err = storage::exec(db, "BEGIN"); !err.empty())
    return make_error(session_path, "results", "cannot read: " + err);
  q.bind_text(1, method);
  q.bind_text(2, params_hash);

  StoredRun run;
  run.method = method;
  run.params_hash = params_hash;
  bool have_run_row = false;
  std::size_t declared_steps = 0;
  std::size_t rows = 0;
  int rc = 0;
  while ((rc = q.step()) == SQLITE_ROW) {
    if (++rows > kMaxResultRows) return make_error(session_path, "results", "more rows than the steps limit");
    if (sqlite3_column_type(q.get(), 0) != SQLITE_INTEGER)
      return make_error(session_path, "results", "step: expected INTEGER");
    const auto step = sqlite3_column_int64(q.get(), 0);
    const std::string where = step == kRunRow ? "results (run row)" : "results, step " + std::to_string(step);
    const std::string type = column_text(q.get(), 2);
    if (type != "text") return make_error(session_path, where, "payload: expected TEXT, got " + type);
    const auto bytes = sqlite3_column_int64(q.get(), 3);
    if (bytes < 0 || static_cast<std::uint64_t>(bytes) > kMaxPayloadBytes)
      return make_error(session_path, where, "payload: " + std::to_string(bytes) + " bytes, limit 16 MiB");
    if (sqlite3_column_type(q.get(), 1) != SQLITE_TEXT)
      return make_error(session_path, where, "params_json: expected TEXT");
    const std::string params_json = column_text(q.get(), 1);
    if (params_json.size() > detail::kMaxTextBytes)
      return make_error(session_path, where, "params_json: longer than the TEXT limit");

    payload_q.reset();  // also clears the bindings
    payload_q.bind_text(1, method);
    payload_q.bind_text(2, params_hash);
    payload_q.bind_int64(3, step);
    if (payload_q.step() != SQLITE_ROW || sqlite3_column_type(payload_q.get(), 0) != SQLITE_TEXT)
      return make_error(session_path, where,
                        std::string("payload: cannot read (") +
                            sqlite_type_name(sqlite3_column_type(payload_q.get(), 0)) + ")");
    const std::string payload = column_text(payload_q.get(), 0);

    if (step == kRunRow) {
      const json j = json::parse(payload, nullptr, false);
      Reader r;
      std::string format, seed;
      int steps = 0;
      if (j.is_discarded() || !j.is_object())
        return make_error(session_path, where, "payload: expected a JSON object");
      if (!r.get(j, "format", format) || !r.get(j, "steps", steps) || !r.get(j, "seed", seed) ||
          !r.get(j, "database", run.database))
        return make_error(session_path, where, "payload: " + r.what);
      if (format != kRunFormat)
        return make_error(session_path, where, "payload: format \"" + format + "\", expected " + kRunFormat);
      if (j.contains("annotations") && !r.get(j, "annotations", run.annotations))  // optional
        return make_error(session_path, where, "payload: " + r.what);
      if (j.contains("revision") && !r.get(j, "revision", run.revision))  // optional
        return make_error(session_path, where, "payload: " + r.what);
      if (steps < 0) return make_error(session_path, where, "payload: steps: expected >= 0");
      char* end = nullptr;
      errno = 0;
      const unsigned long long parsed = std::strtoull(seed.c_str(), &end, 10);
      if (seed.empty() || end == nullptr || *end != '\0' || errno != 0 || seed[0] == '-')
        return make_error(session_path, where, "payload: seed: expected a decimal 64-bit integer");
      run.seed = static_cast<std::uint64_t>(parsed);
      run.params_json = params_json;
      declared_steps = static_cast<std::size_t>(steps);
      have_run_row = true;
      continue;
    }
    if (step != static_cast<std::int64_t>(run.steps.size()))
      return make_error(session_path, where,
                        "missing step " + std::to_string(run.steps.size()) + " (steps must be 0, 1, ...)");
    auto parsed = parse_step_payload(payload);
    if (!parsed) return make_error(session_path, where, parsed.error().message);
    if (parsed->step != step)
      return make_error(session_path, where,
                        "payload: step " + std::to_string(parsed->step) + " in row " + std::to_string(step));
    run.steps.push_back(std::move(*parsed));
  }
  if (rc != SQLITE_DONE)
    return make_error(session_path, "results", "cannot read: " + storage::last_error(db));
  (void)storage::exec(db, "COMMIT");
  if (rows == 0) return std::optional<StoredRun>{};
  if (!have_run_row) return make_error(session_path, "results", "steps without their run row (step -1)");
  if (run.steps.size() != declared_steps)
    return make_error(session_path, "results",
                      "run row declares " + std::to_string(declared_steps) + " steps, " +
                          std::to_string(run.steps.size()) + " stored");
  return std::optional<StoredRun>{std::move(run)};
}

}  // namespace haptoscope::session
