#pragma once
// A heatmap raster (heatmap_raster.hpp) as an OpenGL texture drawn 1:1 into the ImGui window: uploaded
// again only when its input changed. Lives on the GUI thread; the GL context must be current when it
// is destroyed (as VtkView).

#include <imgui.h>

#include "widgets/heatmap_raster.hpp"

namespace haptoscope::widgets {

class HeatmapTexture {
 public:
  HeatmapTexture() = default;
  ~HeatmapTexture();
  HeatmapTexture(const HeatmapTexture&) = delete;
  HeatmapTexture& operator=(const HeatmapTexture&) = delete;

  // Draws the heatmap into `draw_list` at its raster's pixel grid, re-rasterising and uploading first
  // when `input` differs from the last one.
  void draw(ImDrawList* draw_list, const HeatmapInput& input);
  [[nodiscard]] unsigned uploads() const { return uploads_; }  // rasters uploaded so far

 private:
  unsigned texture_ = 0;
  unsigned uploads_ = 0;
  HeatmapInput shown_;
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  bool valid_ = false;
};

}  // namespace haptoscope::widgets
