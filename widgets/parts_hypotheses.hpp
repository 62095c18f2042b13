#pragma once
// Part-fitting object hypotheses in the Hypotheses panel (issue 6, thesis §9.3.4): a hypothesis of a parts
// run (origin "part-fitting", id = its rank at the step) came from one part match per region; hovering its
// origin cell lists them (region, part, Eq 9.3 placement factor) with the Eq 9.2 weight.

#include <cstddef>
#include <optional>
#include <string>

#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {

// "region 0: cuboid#0 (Eq 9.3 1.00)\nregion 3: ..." for hypothesis `rank` of step `step`; "" when the
// step's parts view is not there or has no such hypothesis.
[[nodiscard]] std::string part_fitting_text(const ViewerModel& model, int step, std::size_t rank);

// What part-fitting hypothesis `rank` of step `step` was fitted from: its part matches (one per region)
// and their regions' input points; nullopt when the step's parts view is not there or has no such one.
struct FittedFrom {
  std::size_t parts = 0;
  int points = 0;
};
[[nodiscard]] std::optional<FittedFrom> fitted_from(const ViewerModel& model, int step, std::size_t rank);

// Call right after the item to describe: a tooltip with part_fitting_text when it is hovered.
void describe_part_fitting(const ViewerModel& model, int step, std::size_t rank);

}  // namespace haptoscope::widgets
