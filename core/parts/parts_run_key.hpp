#pragma once
// The key of a stored parts run (issue 4 §2 for recognition by parts): every PartsParams field as
// canonical JSON (stored with the run), and a hash over it and the part set of the database, so a
// change of any parts parameter (--set), or parts rebuilt with other build parameters, is another
// key and is computed, never served from an old run.

#include <string>

#include "core/common/result.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::parts {

// The revision of what recognition by parts computes beyond the engine's (engine::kResultsRevision):
// stored runs of another revision are recomputed. Bump it with a change of core/parts that alters
// results. p1: the first stored parts runs.
inline constexpr const char* kPartsResultsRevision = "parts.p1";

// {"regions": {...}, "exit": {...}, "fitting": {...}, "search": {...}, "filter": params_to_json(filter)}.
[[nodiscard]] std::string parts_params_json(const PartsParams& params);

// What identifies the parts of a database file without decoding them: its parts' build parameters
// (meta.parts_params), parts format and every part's object, index and point counts, hashed.
// Errors: no parts ("build them with haptoscope db build ... --parts"), an unreadable file.
[[nodiscard]] Result<std::string> part_set_identity(const std::string& database_path);

// The cache key's hash: 16 hex digits over parts_params_json(params) and the part set identity.
[[nodiscard]] std::string parts_params_hash(const PartsParams& params, const std::string& part_set_identity);

}  // namespace haptoscope::parts
