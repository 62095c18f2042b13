#pragma once
// The flags `run` and `run --method parts` share (--db, the recognition flags, --top K, --seed S,
// --json, --help), parsed in one place so both accept and refuse the same input, and the JSON of a
// pose they print.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "app/cli_args.hpp"
#include "core/common/result.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::app {

struct RunOutputArgs {
  int top = -1;                       // --top K (1..100000); -1: not given (the command's default)
  std::optional<std::uint64_t> seed;  // --seed S; unset: the session's seed
  bool json = false;                  // --json
};

// --top (described by `top_help`), --seed, --json, --help, in the order the commands print them.
[[nodiscard]] std::vector<FlagSpec> run_output_flag_specs(const char* top_help);

// Every flag of a run command: --db (described by `db_help`), the recognition flags
// (recognition_flag_specs) and the output flags above.
[[nodiscard]] std::vector<FlagSpec> run_flag_specs(const char* db_help, const char* top_help);

// Errors name the flag and what it expects, e.g. "--top: expected 1..100000, got 0".
[[nodiscard]] Result<RunOutputArgs> run_output_args_from(const ParsedArgs& a);

// A pose as 16 numbers, row-major (geometry::to_row_major), as the results JSON stores it.
[[nodiscard]] nlohmann::ordered_json matrix_json(const geometry::Pose& T);

}  // namespace haptoscope::app
