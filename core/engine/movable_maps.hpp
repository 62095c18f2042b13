#pragma once
// The map PC^k_cum,t a bricpsf-movable hypothesis carries (METHOD.md §7), rebuilt from its per-step
// records and the session's measurements. A computed run's snapshots hold the maps
// (TrackedHypothesis::map); a run served from the results cache does not (the results table stores
// poses, weights and the per-step ICP corrections, not clouds), so the viewer rebuilds the one map it
// shows. The rebuild repeats the method's map update: at the origin step map = voxel(PC_new); at each
// later valid step map = voxel(dT map ∪ PC_new) with dT the step's stored ICP correction; a step that
// is invalid or has no more than min_valid_points new points keeps the map.

#include "core/geometry/pose.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::engine {

// The hypothesis's map after step `step` (its snapshot's step). `session` is the session the run
// used (annotations applied), `params` the run's parameters. Empty when the hypothesis has no
// origin step at or before `step`.
[[nodiscard]] geometry::Cloud rebuild_movable_map(const session::Session& session,
                                                  const recognition::RecognitionParams& params,
                                                  const recognition::TrackedHypothesis& hypothesis, int step);

}  // namespace haptoscope::engine
