#pragma once
// The recognition flags shared by `run` and `eval` (issue 4 §3): --method, --params, --set and
// --no-free-space, parsed and validated in one place so both commands accept and refuse the same input.

#include <optional>
#include <vector>

#include "app/cli_args.hpp"
#include "core/common/result.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"

namespace haptoscope::app {

struct RecognitionArgs {
  std::optional<recognition::Method> method;  // unset: the session's default method
  recognition::RecognitionParams params;      // thesis defaults, then --params, --no-free-space, --set
};

// The four flag specs, in the order the commands print them.
[[nodiscard]] std::vector<FlagSpec> recognition_flag_specs();

// Applies --params FILE, --no-free-space and every --set in that order, then validates the result;
// errors name the flag and the parameter.
[[nodiscard]] Result<RecognitionArgs> recognition_args_from(const ParsedArgs& args);

}  // namespace haptoscope::app
