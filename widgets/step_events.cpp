#include "widgets/step_events.hpp"

namespace haptoscope::widgets {

std::vector<StepEventMark> step_events(const ViewerModel& model) {
  std::vector<StepEventMark> marks;
  std::string previous_top1;
  bool previous_correct = false;
  for (int k = 0; k < model.steps(); ++k) {
    const auto snap = model.snapshot(k);
    if (!snap) break;
    if (!snap->valid) marks.push_back({k, StepEvent::invalid_step, "invalid step"});
    const std::string top1 = snap->object_names.empty() ? std::string("(none)") : snap->object_names.front();
    if (k > 0 && top1 != previous_top1)
      marks.push_back({k, StepEvent::top1_changed, "top-1: " + previous_top1 + " -> " + top1});
    if (const auto m = model.metrics(k)) {  // against the annotated ground truth
      const bool correct = m->correct;
      if (correct && (k == 0 || !previous_correct))
        marks.push_back({k, StepEvent::truth_entered_top1, "ground truth enters top-1"});
      if (!correct && k > 0 && previous_correct)
        marks.push_back({k, StepEvent::truth_left_top1, "ground truth leaves top-1"});
      previous_correct = correct;
    }
    previous_top1 = top1;
  }
  return marks;
}

}  // namespace haptoscope::widgets
