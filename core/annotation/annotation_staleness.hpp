#pragma once
// Which results a run no longer matches after annotation edits (issue 7, "the viewer shows which
// results are stale"): the steps whose validity changed (an "invalid"/"valid" label added or
// removed), the pads whose dead-sensel mask changed, and the steps whose ground truth changed
// (object or pose: the metrics). Validity and masks change the recognition itself (results_hash);
// ground truth only the metrics the engine computes beside it. Either way the run must be redone.

#include <string>
#include <vector>

#include "core/annotation/annotation_types.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::annotation {

struct Staleness {
  std::vector<int> validity_steps;      // steps whose effective validity differs, ascending
  std::vector<int> mask_sensors;        // sensor ids whose mask differs, ascending
  std::vector<int> ground_truth_steps;  // steps whose ground-truth pose differs, ascending
  bool ground_truth_object = false;     // the ground-truth object differs
  [[nodiscard]] bool any() const {
    return !validity_steps.empty() || !mask_sensors.empty() || !ground_truth_steps.empty() ||
           ground_truth_object;
  }
  // "step validity (steps 2, 3), masks (pad 1), ground truth (object; steps 2-3)"; "" when none.
  [[nodiscard]] std::string summary(const session::Session& session) const;
};

// What differs between the annotations a run honoured (`run`) and the current ones (`now`).
[[nodiscard]] Staleness staleness(const session::Session& session, const Annotations& run,
                                  const Annotations& now);

}  // namespace haptoscope::annotation
