#pragma once
// How annotations feed the engine (issue 7): the session as recognition should see it, the hash of
// what changes results (part of the results cache key), and whether stored results are stale.

#include <optional>
#include <string>

#include "core/annotation/annotation_types.hpp"
#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::annotation {

// A copy of `session` with the annotations applied:
// - a step labelled "invalid" gets valid = false (recognition skips it: no update, the snapshot is
//   marked invalid); a step labelled "valid" gets valid = true; other labels change nothing;
// - masked sensels read 0 (no compression, so the sensor model never makes a contact point of them);
// - the annotated ground-truth object and poses replace the recorded ones for the metrics (steps
//   without an annotated pose keep the recorded pose; a session recorded without ground truth gets
//   ground truth once every step has an annotated pose, with the true wrist pose = the believed one).
[[nodiscard]] session::Session annotated_session(const session::Session& session, const Annotations& a);

// The ground truth annotated_session gives the metrics, without copying the measurements: the
// annotated object and poses over the recorded ones; nullopt when there is none (no recorded ground
// truth and not every step annotated). What the viewer shows as ground truth (ghost, pose errors,
// rank of the true object) while annotations are edited.
[[nodiscard]] std::optional<session::GroundTruth> effective_ground_truth(const session::Session& session,
                                                                         const Annotations& a);

// 16 hex digits (FNV-1a 64) over the steps whose validity the annotations change and the masks, or
// "" when the annotations change no result (so runs stored before annotating stay valid).
// Ground truth is not part of it: metrics are computed when results are shown, never stored.
[[nodiscard]] std::string results_hash(const session::Session& session, const Annotations& a);

enum class StoredResults { none, current, stale };
[[nodiscard]] const char* to_string(StoredResults s);

// Whether the run stored for (method, params_hash) was computed with `annotation_hash` (current),
// with other annotations (stale: re-run it), or does not exist (none).
[[nodiscard]] Result<StoredResults> stored_results_state(const std::string& session_path,
                                                         const std::string& method,
                                                         const std::string& params_hash,
                                                         const std::string& annotation_hash);

}  // namespace haptoscope::annotation
