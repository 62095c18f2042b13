#pragma once
// The parameters of recognition by parts from the recognition flags (--params, --set, --no-free-space),
// shared by `run --method parts` and `eval --method parts` so both accept and refuse the same input:
// the parts defaults (PartsParams), --params FILE replacing the region filters' parameters, and each
// --set on top (the parts' own names, part_*, and every recognition name; parts::set_parts_param).

#include "app/cli_args.hpp"
#include "core/common/result.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::app {

[[nodiscard]] Result<parts::PartsParams> parts_params_from(const ParsedArgs& args);

}  // namespace haptoscope::app
