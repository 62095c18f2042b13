#pragma once
// The recording's edge settings as the defaults of a parts replay (sessions/FORMAT.md
// "recording_params", docs/parts.md "Recording parameters"): a session recorded by the edge follower
// stores its contact-periphery threshold (`edge_max_rise`); the replay's Tactile-Image edges must be
// detected with the same threshold to be the edges the follower saw. An explicit
// `--set part_edge_max_rise=X` (RegionParams::edge_max_rise_given) wins; a session without the value
// (format 1/2, or another recorder) keeps the params' own value (the default: every edge).

#include <string>

#include "core/parts/part_params.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::parts {

// Where RegionParams::edge_max_rise of a run came from.
enum class EdgeMaxRiseSource { defaults, set, recording };
[[nodiscard]] const char* to_string(EdgeMaxRiseSource source);

// `params` with the session's recorded edge settings applied (see above).
[[nodiscard]] PartsParams with_recording_params(PartsParams params, const session::SessionMetadata& metadata);

// What with_recording_params does for `params` on this session.
[[nodiscard]] EdgeMaxRiseSource edge_max_rise_source(const PartsParams& params,
                                                     const session::SessionMetadata& metadata);

}  // namespace haptoscope::parts
