#pragma once
// The 3-D Scene's edge layer (issue 6, viewer; thesis §8.3): the cumulative 3-D edges of the session
// up to the current step (core/mapping: every Tactile Image's Canny + Sobel edges in the world frame,
// Eq 3.3, merged by distance, connected end points dropped) — each edge's points in a magenta shade
// per edge id, its end points green when explored and red when not, each with a short line along its
// propagation direction. Rebuilt incrementally as the step advances (from step 0 when it goes back).
// Toggled by the "edges" checkbox (input scripts: "scene.edges"); off by default.

#include <memory>

#include "widgets/colormap.hpp"
#include "widgets/viewer_model.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

inline constexpr Rgb kExploredEndColour{60, 220, 90};
inline constexpr Rgb kUnexploredEndColour{255, 20, 20};

class SceneEdgesLayer {
 public:
  explicit SceneEdgesLayer(vtkRenderer* renderer);
  ~SceneEdgesLayer();
  SceneEdgesLayer(const SceneEdgesLayer&) = delete;
  SceneEdgesLayer& operator=(const SceneEdgesLayer&) = delete;

  void draw_toggle();  // the "edges" checkbox (on the current line)
  // Follows the model's session and step; point sizes scaled by `scale` (figure export).
  void update(const ViewerModel& model, float point_size);
  [[nodiscard]] bool shown() const { return shown_; }
  void set_shown(bool shown) { shown_ = shown; }
  [[nodiscard]] std::size_t edge_count() const;  // cumulative edges at the current step

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool shown_ = false;
};

// A magenta shade per edge id (distinct from viridis and the other layer colours).
[[nodiscard]] Rgb edge_colour(int edge_id);

}  // namespace haptoscope::widgets
