#pragma once
// The 3-D Scene's recognition-by-parts layer (issue 6, viewer; thesis §9.3.1): for a parts run, every
// region's input points and its cumulative edge in the region's colour (parts_colours.hpp, by region
// id), the end points green when explored and red when not, each with a short line along its
// propagation direction; cumulative edges that are no region yet in grey. Toggled by the "regions"
// checkbox (input scripts: "scene.regions"); on by default, drawn only when the run is a parts run.

#include <memory>

#include "widgets/viewer_model.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

class PartsSceneLayer {
 public:
  explicit PartsSceneLayer(vtkRenderer* renderer);
  ~PartsSceneLayer();
  PartsSceneLayer(const PartsSceneLayer&) = delete;
  PartsSceneLayer& operator=(const PartsSceneLayer&) = delete;

  void draw_toggle(
      const ViewerModel& model);  // the "regions" checkbox (on the current line), parts runs only
  // Follows the model's parts view of the current step; sizes scaled by `point_size` (pixels).
  void update(const ViewerModel& model, float point_size);
  [[nodiscard]] bool shown() const { return shown_; }
  void set_shown(bool shown) { shown_ = shown; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool shown_ = true;
};

}  // namespace haptoscope::widgets
