#pragma once
// Events of the exploration for the Timeline's markers, derived from the published snapshots: the
// top-1 object changes, the ground-truth object enters or leaves top-1, a step is invalid.

#include <string>
#include <vector>

#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {

enum class StepEvent { top1_changed, truth_entered_top1, truth_left_top1, invalid_step };

struct StepEventMark {
  int step = 0;
  StepEvent event = StepEvent::top1_changed;
  std::string text;  // "top-1: cuboid -> hex_nut"
};

// Over the steps published so far, in step order.
[[nodiscard]] std::vector<StepEventMark> step_events(const ViewerModel& model);

}  // namespace haptoscope::widgets
