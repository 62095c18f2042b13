#pragma once
// How much of the 3-D Scene's older contact cloud a frame draws (issue 5 §6). On llvmpipe a new step's
// re-render costs about 30 ms at 1600x1000, most of it per point primitive (51.6k sphere impostors):
// halving the render size or dropping the impostor shading saved 10-20 %, hiding the older contacts
// about half (docs/performance.md "Session 7"). So while a re-run streams results into a view that
// follows the newest step, the older contacts are drawn with a point budget (every k-th point, in cloud
// order, so every step keeps its share; slightly larger points keep the coverage), as VTK's LOD actors
// do during interaction. This step's points are always drawn whole. Once the stream ends, the user
// steps away from the newest step, or the cloud fits the budget, the full cloud is drawn again. Headless
// renders and exports (render, figure, Ctrl+E) never stream: `progressive` is off there, so a recipe
// reproduces the full image.

#include <cstddef>

namespace haptoscope::widgets {

struct SceneDetailInput {
  bool progressive = false;      // the interactive viewer (ViewerUi::progressive_scene); off: always full
  bool engine_running = false;   // a run is computing and publishing steps
  bool following = false;        // the shown step is the newest published one (the view follows the run)
  std::size_t older_points = 0;  // older contacts the full view would draw
};

struct SceneDetail {
  bool reduced = false;            // fewer older contacts than the full view
  std::size_t older_stride = 1;    // every older_stride-th older contact is drawn
  float older_point_scale = 1.0f;  // their point size factor (coverage), 1 when not reduced
};

// Older contacts drawn at most per frame while a run streams: about what llvmpipe draws in ~5 ms.
inline constexpr std::size_t kStreamingPointBudget = 10000;
// The reduced points' size factor grows as sqrt(stride) (the area a drawn point stands for), up to this.
inline constexpr float kMaxStreamingPointScale = 1.5f;

[[nodiscard]] SceneDetail scene_detail(const SceneDetailInput& input,
                                       std::size_t point_budget = kStreamingPointBudget);

}  // namespace haptoscope::widgets
