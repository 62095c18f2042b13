#include "widgets/heatmap_raster.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::widgets {

HeatmapRaster rasterize_heatmap(const HeatmapInput& in) {
  HeatmapRaster r;
  if (in.rows <= 0 || in.cols <= 0 || !(in.cell > 0)) return r;
  const float w = in.cell * static_cast<float>(in.cols), h = in.cell * static_cast<float>(in.rows);
  r.x0 = static_cast<int>(std::floor(in.x));
  r.y0 = static_cast<int>(std::floor(in.y));
  r.width = static_cast<int>(std::ceil(in.x + w)) - r.x0;
  r.height = static_cast<int>(std::ceil(in.y + h)) - r.y0;
  r.pixels.assign(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height), 0u);
  const int n = in.rows * in.cols;
  for (int py = 0; py < r.height; ++py) {
    const float cy = static_cast<float>(r.y0 + py) + 0.5f - in.y;  // pixel centre in pad coordinates
    if (cy < 0 || cy >= h) continue;
    const int row = std::min(in.rows - 1, static_cast<int>(cy / in.cell));
    const float fy = cy - static_cast<float>(row) * in.cell;  // within the sensel
    for (int px = 0; px < r.width; ++px) {
      const float cx = static_cast<float>(r.x0 + px) + 0.5f - in.x;
      if (cx < 0 || cx >= w) continue;
      const int col = std::min(in.cols - 1, static_cast<int>(cx / in.cell));
      const int j = row * in.cols + col;
      if (j >= n || j >= static_cast<int>(in.fill.size())) continue;
      ImU32 colour = in.fill[static_cast<std::size_t>(j)];
      if (j < static_cast<int>(in.outlined.size()) && in.outlined[static_cast<std::size_t>(j)]) {
        const float fx = cx - static_cast<float>(col) * in.cell;
        const float lo = in.outline_inset, hi = in.cell - in.outline_inset, t = in.outline_width;
        const bool within_x = fx >= lo && fx <= hi, within_y = fy >= lo && fy <= hi;
        const bool near_x = (fx >= lo && fx < lo + t) || (fx > hi - t && fx <= hi);
        const bool near_y = (fy >= lo && fy < lo + t) || (fy > hi - t && fy <= hi);
        if ((near_x && within_y) || (near_y && within_x)) colour = in.outline;
      }
      r.pixels[static_cast<std::size_t>(py) * static_cast<std::size_t>(r.width) +
               static_cast<std::size_t>(px)] = colour;
    }
  }
  return r;
}

}  // namespace haptoscope::widgets
