#pragma once
// The parameters a run uses on one session: RecognitionParams' values that default to "from the
// session" resolved from what the session records (a project choice, not in the thesis;
// docs/accuracy.md "Session 9: sigma_eef from the session"). The engine runs, hashes (results cache key,
// random streams) and reports the effective parameters, so a stored run is keyed by the values it was
// made with, and an explicit value (`--set sigma_eef=0`, a parameter file) always wins.
//
// Today one value depends on the session: sigma_eef, the per-step EEF error that static BRICPSF
// corrects each hypothesis' contact points for (step_offsets.hpp). Measured (12 + 12 sessions, 45
// objects): at 1 cm underwater rises 50 -> 67-83 % at step 15, on ground (2 mm EEF error) sigma_eef
// 1 cm or 2 mm lowered the rate, so the correction is on only where the recorded error is large.

#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::engine {

// The per-step EEF position error a simulated session was recorded with (std dev per world axis, m):
// its recorder preset's (METHOD.md §10; sim::ScenarioPreset::eef_sigma in core/sim/scenario_presets.cpp,
// which a test keeps equal): ground and movable 2 mm, underwater, deep-sea and corroded 1 cm; 0 for
// hardware sessions and unknown presets (nothing recorded).
[[nodiscard]] double recorded_eef_sigma(const session::SessionMetadata& metadata);

// The smallest recorded EEF error that the static method corrects for by default: one contact point's
// point-to-plane std dev of the offset fit (StepOffsetParams::sigma_point, 3 mm). A smaller per-step
// shift hides in the points' own scatter (ground, 2 mm: the correction lowered the rate).
[[nodiscard]] double min_recorded_eef_sigma();

// `requested` with a negative sigma_eef ("from the session", the default) replaced by
// recorded_eef_sigma(metadata) for Method::bricpsf when that exceeds min_recorded_eef_sigma(), else by
// 0 (no correction; the other methods do not read it). Every other value as requested.
[[nodiscard]] recognition::RecognitionParams effective_params(const recognition::RecognitionParams& requested,
                                                              recognition::Method method,
                                                              const session::SessionMetadata& metadata);

}  // namespace haptoscope::engine
