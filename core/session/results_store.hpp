#pragma once
// Recognition results stored in a session's `results` table (sessions/FORMAT.md): derived data,
// keyed by (method, params_hash), one row per step with a JSON payload plus one run row (step -1).
// Storing a run replaces an earlier run with the same key in one transaction; the measurement
// tables are never touched.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::session {

// One ranked hypothesis after a step (plain values: the session module knows no recognition types).
struct StoredHypothesis {
  int rank = 1;          // 1 = top-1
  std::int64_t id = -1;  // stable hypothesis id
  std::string object;    // database object name
  double weight = 0.0, wt_cont = 0.0, wt_free = 0.0, log_weight = 0.0;
  std::array<double, 16> T_world_object{};  // row-major
  std::string origin;                       // "ransac" | "evolved" | "part-fitting"
  int origin_step = -1;
  std::array<double, 16> icp_correction{};  // row-major, world frame: T_after = correction * T_before
};

// Per-stage times of a step (ms), as measured when the run was computed.
struct StoredStageTimes {
  double mapping_ms = 0.0, features_ms = 0.0, pruning_ms = 0.0, ransac_ms = 0.0, icp_ms = 0.0,
         evaluation_ms = 0.0, free_space_ms = 0.0;
};

struct StoredStep {
  int step = 0;
  bool valid = true;
  double time_ms = 0.0;  // whole step (mapping + recognition)
  StoredStageTimes stages;
  std::vector<StoredHypothesis> hypotheses;  // ranked, best first
  // A method's own per-step results (engine::MethodExtension; recognition by parts: regions, part
  // matches, part-fitting hypotheses, request): one JSON object as text, stored as the payload's
  // "detail" member; "" = none. Its content is the method's (versioned by its own "format").
  std::string detail_json;
};

struct StoredRun {
  std::string method;             // "bricpsf", ...
  std::string params_hash;        // recognition::params_hash
  std::string params_json;        // recognition::params_to_json
  std::uint64_t seed = 0;         // the seed the run used
  std::string database;           // content hash of the object database it ran against
  std::string annotations;        // annotation hash the run honoured ("" none; core/annotation)
  std::string revision;           // the results revision of the code that made it ("" before r2; engine.hpp)
  std::vector<StoredStep> steps;  // steps 0, 1, ..., in order
};

// Replaces every row of (run.method, run.params_hash) by this run in ONE transaction. The file must
// exist and be a valid session (same checks as read_session); it is opened read-write, never created.
// Errors: read-only file ("read-only ... results cannot be stored"), a locked file (busy after the
// timeout), or a bad session name the file.
[[nodiscard]] Status store_results(const std::string& session_path, const StoredRun& run);

// The stored run for the key, or nullopt when there is none. A run row without its steps, a missing
// step or a malformed payload is an error naming the file, the step and the field.
[[nodiscard]] Result<std::optional<StoredRun>> load_results(const std::string& session_path,
                                                            const std::string& method,
                                                            const std::string& params_hash);

// The payload encoding (exposed for tests and tools): one step as JSON text and back.
[[nodiscard]] std::string step_payload_json(const StoredStep& step);
[[nodiscard]] Result<StoredStep> parse_step_payload(const std::string& text);

}  // namespace haptoscope::session
