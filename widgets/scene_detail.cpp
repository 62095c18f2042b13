#include "widgets/scene_detail.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::widgets {

SceneDetail scene_detail(const SceneDetailInput& input, std::size_t point_budget) {
  SceneDetail d;
  if (!input.progressive || !input.engine_running || !input.following || point_budget == 0) return d;
  if (input.older_points <= point_budget) return d;
  d.reduced = true;
  d.older_stride = (input.older_points + point_budget - 1) / point_budget;  // ceil: at most the budget
  d.older_point_scale =
      std::min(kMaxStreamingPointScale, static_cast<float>(std::sqrt(static_cast<double>(d.older_stride))));
  return d;
}

}  // namespace haptoscope::widgets
