#pragma once
// Recognition by parts over a recorded session (`haptoscope run --method parts`): step by step the
// session's Tactile Images through the mapping (PC_cum, PC_free: mapping::SessionMapper) and the
// edge pipeline (sensor::detect_edges -> edges_to_world -> mapping::CumulativeEdges, as the edge
// follower built them while recording), then one PartsRecognizer step.

#include <atomic>
#include <cstdint>
#include <functional>

#include "core/common/result.hpp"
#include "core/parts/parts_recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::parts {

struct PartsSessionStep {
  int step = 0;
  bool valid = true;
  std::size_t contact_points = 0;  // |PC_cum,t|
  std::size_t free_points = 0;     // |PC_free,t|
  std::size_t edges = 0;           // independent cumulative edges
  double mapping_ms = 0.0;         // fusion, free space and edges of this step
  PartsStepOutput out;
};

// `params` take the session's recorded edge settings (parts/recording_params.hpp) and, as in the
// engine, params.filter its effective values (engine::effective_params, e.g. sigma_eef -1 -> 0).
// Calls `on_step` after every step (in order). Fails for a session without Tactile Images of a
// contact sensor; `cancel` stops between steps.
[[nodiscard]] Status run_parts_session(const session::Session& session, const PartDatabase& parts,
                                       const PartsParams& params, std::uint64_t seed,
                                       const std::function<void(const PartsSessionStep&)>& on_step,
                                       const std::atomic<bool>* cancel = nullptr);

}  // namespace haptoscope::parts
