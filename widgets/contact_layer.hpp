#pragma once
// The 3-D Scene's cumulative contact cloud without this step's points (issue 5 §2): coloured (viridis)
// by acquisition step, or by height z over the whole cloud's z range. Stepping forward through a run
// only appends the previous step's points (PC_cum keeps earlier points at their indices:
// mapping/contact_map.hpp), so update() compares the wanted points and colours with the ones shown and
// writes only from the first difference on (issue 5 §6); the result equals a build from scratch.

#include <cstddef>
#include <vector>

#include "core/engine/engine.hpp"
#include "widgets/colormap.hpp"
#include "widgets/point_layer.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

// The older points of a snapshot and their colours (no VTK): every point of cumulative_cloud not
// acquired at snapshot.step, in cloud order, and the indices of this step's points.
struct ContactSplit {
  geometry::Cloud older;
  std::vector<Rgb> older_colours;
  std::vector<std::size_t> current;  // into cumulative_cloud
};
[[nodiscard]] ContactSplit split_contacts(const engine::StepResult& snapshot, bool by_height);

class ContactLayer {
 public:
  explicit ContactLayer(vtkRenderer* renderer) : layer_(renderer) {}
  // Shows the snapshot's older points, or every stride-th of them (older indices 0, stride, 2 stride ...:
  // a streaming re-run's point budget, widgets/scene_detail.hpp); returns the whole split (for the
  // current-step layer). The shown prefix is kept as for stride 1 when the stride stays the same.
  ContactSplit update(const engine::StepResult& snapshot, bool by_height, std::size_t stride = 1);
  void clear();
  void set_style(float point_size, float opacity, bool spheres) {
    layer_.set_style(point_size, opacity, spheres);
  }
  void set_visible(bool visible) { layer_.set_visible(visible); }
  [[nodiscard]] const PointLayer& layer() const { return layer_; }
  // Points the last update() kept from the one before (tests: an appended step keeps them all).
  [[nodiscard]] std::size_t kept() const { return kept_; }

 private:
  PointLayer layer_;
  geometry::Cloud shown_;  // what layer_ holds, to find the first difference
  std::vector<Rgb> shown_colours_;
  std::size_t kept_ = 0;
};

}  // namespace haptoscope::widgets
