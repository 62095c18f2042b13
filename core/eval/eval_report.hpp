#pragma once
// The result of `haptoscope eval` as a value and as JSON: what was evaluated (method, parameter hash,
// database content hash, the session list), the raw per-run per-step metrics ("runs_detail") and
// the per-step aggregates computed from them. Shards of one evaluation merge into exactly the report
// of the unsharded run: runs are kept in session-list order, so the aggregates are bit-identical
// (doubles survive the JSON round trip: shortest round-trip representation).
//
// JSON (keys in this order; "runs" and "per_step" are the fixed interface of issue 4 §3):
//   {"runs": int, "per_step": [{"step", "recognition_rate", "pose_error_m", "pose_error_ci95_m",
//    "position_error_m", "orientation_error_rad", "time_ms", "runs", "correct_runs",
//    "symmetric_pose_error_m", "symmetric_pose_error_ci95_m"}],
//    "method": str, "params_hash": str, "params": {...}, "database": {"content_hash": str},
//    "sessions": {"total": int, "hash": str}, "shard": {"index": int, "count": int},
//    "runs_detail": [{"position": int, "session": str, "object": str,
//                     "steps": [{"step", "correct", "true_rank", "pose_error_m", "position_error_m",
//                                "orientation_error_rad", "time_ms", "symmetric_pose_error_m"}]}]}
// (the symmetric_* fields, ADD-S, were added later: reading a report without them takes pose_error_m)
// Recognition by parts (runs whose steps carry RunStep::part) adds, and only then: per_step
// "part_recognition_rate", "part_correct_runs", "part_id_rate", "part_pose_error_m"; runs_detail steps
// "part_correct", "part_id_correct", "part_rank", "part_pose_error_m"; and, last, "part_definition":
// {"top_k", "pose_tolerance_m", "pose_error"}. The CSV then has four more columns (same names).

#include <string>
#include <utility>
#include <vector>

#include "core/common/result.hpp"
#include "core/eval/aggregate.hpp"
#include "core/eval/shard.hpp"

namespace haptoscope::eval {

struct EvalHeader {
  std::string method;              // "bricpsf", ...
  std::string params_hash;         // recognition::params_hash
  std::string params_json;         // recognition::params_to_json
  std::string database_hash;       // database content hash
  std::size_t sessions_total = 0;  // sessions in the whole list (all shards)
  std::string sessions_hash;       // sessions_hash() of the whole list
  bool operator==(const EvalHeader&) const = default;
};

struct PositionedRun {
  std::size_t position = 0;  // 0-based position of the session in the whole list
  RunRecord run;
};

struct EvalReport {
  EvalHeader header;
  Shard shard;                      // 1/1 for an unsharded or a merged report
  std::vector<PositionedRun> runs;  // ascending position
};

// FNV-1a 64 over the paths as given (each followed by '\n'), 16 hex digits.
[[nodiscard]] std::string sessions_hash(const std::vector<std::string>& paths);

[[nodiscard]] std::vector<RunRecord> records_of(const EvalReport& report);  // in position order

// Some step of some run carries part metrics (recognition by parts).
[[nodiscard]] bool has_part_metrics(const EvalReport& report);

// Pretty-printed JSON (2-space indent) with the aggregates of records_of(report).
[[nodiscard]] std::string report_to_json(const EvalReport& report);

// Parses report_to_json output; errors name `file` and the field (per_step is ignored: recomputed).
[[nodiscard]] Result<EvalReport> report_from_json(const std::string& text, const std::string& file);
[[nodiscard]] Result<EvalReport> read_report(const std::string& path);

// Merges the shards (file name, report) of one evaluation: same method, parameter hash, database
// and session list, every shard 1..n exactly once, each run at a position of its shard. Errors name
// the file that does not fit.
[[nodiscard]] Result<EvalReport> merge_reports(const std::vector<std::pair<std::string, EvalReport>>& shards);

// CSV with a header line: step,runs,correct_runs,recognition_rate,pose_error_m,pose_error_ci95_m,
// position_error_m,orientation_error_rad,time_ms,symmetric_pose_error_m,symmetric_pose_error_ci95_m
// (+ part_recognition_rate,part_correct_runs,part_id_rate,part_pose_error_m when some step has parts).
[[nodiscard]] std::string aggregates_csv(const std::vector<StepAggregate>& aggregates);

}  // namespace haptoscope::eval
