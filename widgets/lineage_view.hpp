#pragma once
// The lineage "river" of the hypotheses (issue 5 §2; the interactive form of thesis Fig. 10.6): x is
// the exploration step, y the rank (top-1 at the top); every hypothesis id that was in the top-k at
// some published step is one band, drawn as a plateau at its rank in each step where it is in the
// top-k, joined step to step, leaving through the bottom when it drops out. Bands are coloured by
// object; the selected hypothesis is outlined. Hover names the object, click goes to that step and
// selects the hypothesis.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

struct LineagePoint {
  int step = 0;
  int rank = 0;  // 0 = top-1; always < k
  double weight = 0.0;
};

struct LineageBand {
  std::int64_t id = -1;
  int object = -1;
  std::string object_name;
  int origin_step = -1;
  std::vector<LineagePoint> points;  // in step order
};

struct Lineage {
  int steps = 0;  // x axis: the session's steps
  int k = 0;
  std::vector<LineageBand> bands;  // in order of first appearance (step, rank)
};

// The river over the model's published snapshots (steps without a snapshot have no points).
[[nodiscard]] Lineage build_lineage(const ViewerModel& model, int k);

struct LineageViewState {
  Lineage lineage;
  int built_published = -1, built_k = -1;
  const void* built_first = nullptr;  // snapshot(0) the lineage was built from (a new run replaces it)
  int built_steps = -1;
  std::array<float, 4> plot_rect{0, 0, 0, 0};  // last plot area x, y, w, h (display pixels), for recipes
};

// Draws the river into a width x height area at the cursor (nothing when too small).
void draw_lineage(PanelContext& ctx, LineageViewState& state, int k, float width, float height);

}  // namespace haptoscope::widgets
