#pragma once
// A Tactile Image heatmap as pixels (issue 5 §6, docs/performance.md "Session 9"). Drawn as ImGui
// rectangles, a 6-pad step costs ~13.5k triangles per frame (a filled rectangle per sensel and an
// anti-aliased outline per contact sensel), about a third of an idle frame's llvmpipe time at
// 1600x1000. As one texture per pad the panel draws 6 quads, and the pixels are made only when what
// they show changes. Pure: no GL here (heatmap_texture.hpp uploads them).

#include <imgui.h>

#include <cstdint>
#include <vector>

namespace haptoscope::widgets {

struct HeatmapInput {
  float x = 0, y = 0;          // the pad's top-left corner on screen (display pixels)
  float cell = 1;              // sensel size, pixels
  int rows = 0, cols = 0;      // sensels, row-major
  std::vector<ImU32> fill;     // per sensel (rows * cols; missing ones are not drawn)
  std::vector<bool> outlined;  // per sensel: an inner outline (in contact)
  ImU32 outline = IM_COL32_WHITE;
  float outline_inset = 1;  // the outline's frame starts this far inside the cell (pixels)
  float outline_width = 1;  // and is this wide (pixels)
  bool operator==(const HeatmapInput&) const = default;
};

struct HeatmapRaster {
  int x0 = 0, y0 = 0;         // screen position of pixel (0, 0): the pixel grid the pad covers
  int width = 0, height = 0;  // pixels
  std::vector<ImU32> pixels;  // row-major, top row first; transparent where no sensel is
};

// Each pixel takes the colour of the sensel under its centre, or the outline colour when its centre
// lies on an outlined sensel's inner frame: outline_width wide, starting outline_inset inside each side
// (as ImGui's AddRect(a + inset, b - inset) with that thickness).
[[nodiscard]] HeatmapRaster rasterize_heatmap(const HeatmapInput& input);

}  // namespace haptoscope::widgets
