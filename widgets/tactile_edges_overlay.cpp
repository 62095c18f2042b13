#include "widgets/tactile_edges_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

#include "core/sensor/tactile_edges.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct TactileEdgesState {
  bool show = false;
  // The edges of the images of one step (detection is cheap, but not every frame): rebuilt when the
  // session, the step or the contact threshold change.
  const session::Session* session = nullptr;
  int step = -1;
  double threshold = -1.0;
  std::map<int, std::vector<sensor::TactileEdge2d>> by_sensor;
};

TactileEdgesState& state(PanelContext& ctx) { return ctx.ui.panel_state<TactileEdgesState>("tactile_edges"); }

const std::vector<sensor::TactileEdge2d>& edges_of(PanelContext& ctx, const sensor::SensorLayout& layout,
                                                   const sensor::TactileImage& image) {
  TactileEdgesState& s = state(ctx);
  const double threshold = ctx.model.params().contact_threshold;
  if (s.session != ctx.model.session() || s.step != ctx.model.step() || s.threshold != threshold) {
    s.by_sensor.clear();
    s.session = ctx.model.session();
    s.step = ctx.model.step();
    s.threshold = threshold;
  }
  auto it = s.by_sensor.find(image.sensor_id);
  if (it == s.by_sensor.end()) {
    sensor::EdgeDetectionParams params;
    params.contact_threshold = threshold;
    it = s.by_sensor.emplace(image.sensor_id, sensor::detect_edges(image, layout, params)).first;
  }
  return it->second;
}

}  // namespace

bool tactile_edges_shown(PanelContext& ctx) { return state(ctx).show; }
void set_tactile_edges_shown(PanelContext& ctx, bool shown) { state(ctx).show = shown; }

bool draw_tactile_edges_toggle(PanelContext& ctx) {
  TactileEdgesState& s = state(ctx);
  ImGui::Checkbox("edges", &s.show);
  note_item("tactile.edges");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Canny + Sobel edges of each image (METHOD.md §1): edge sensels, end points (grey: on\n"
        "the image border) and their propagation directions");
  return s.show;
}

void draw_tactile_edges(PanelContext& ctx, const sensor::SensorLayout& layout,
                        const sensor::TactileImage& image, ImVec2 corner, float cell) {
  if (!state(ctx).show || layout.cols <= 0) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float scale = ctx.ui.scale;
  const float thickness = std::max(2.0f * scale, cell * 0.22f);
  auto centre = [&](int sensel) {
    const int row = sensel / layout.cols, col = sensel % layout.cols;
    return ImVec2(corner.x + (col + 0.5f) * cell, corner.y + (row + 0.5f) * cell);
  };
  for (const sensor::TactileEdge2d& edge : edges_of(ctx, layout, image)) {
    const auto& v = edge.sensels;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const ImVec2 a = centre(v[i]);
      dl->AddCircleFilled(a, thickness * 0.75f, kEdgeColour);
      for (std::size_t k = i + 1; k < v.size(); ++k) {  // join 8-connected neighbours
        const int dr = std::abs(v[i] / layout.cols - v[k] / layout.cols);
        const int dc = std::abs(v[i] % layout.cols - v[k] % layout.cols);
        if (dr <= 1 && dc <= 1) dl->AddLine(a, centre(v[k]), kEdgeColour, thickness);
      }
    }
    for (const sensor::EdgeEndPoint2d& end : edge.end_points) {
      const ImVec2 p = centre(end.sensel);
      dl->AddCircle(p, cell * 0.45f + thickness, end.on_border ? kBorderEndPointColour : kEndPointColour, 16,
                    thickness * 0.8f);
      // Pad frame: rows run along +x (screen down), columns along +y (screen right).
      const double n = end.direction.norm();
      if (!(n > 0.0)) continue;
      const ImVec2 d(static_cast<float>(end.direction.y() / n), static_cast<float>(end.direction.x() / n));
      const float length = cell * 2.2f;
      const ImVec2 tip(p.x + d.x * length, p.y + d.y * length);
      dl->AddLine(p, tip, kDirectionColour, thickness * 0.8f);
      const ImVec2 side(-d.y, d.x);
      const float head = std::max(cell * 0.5f, 4.0f * scale);
      dl->AddTriangleFilled(
          tip, ImVec2(tip.x - d.x * head + side.x * head * 0.5f, tip.y - d.y * head + side.y * head * 0.5f),
          ImVec2(tip.x - d.x * head - side.x * head * 0.5f, tip.y - d.y * head - side.y * head * 0.5f),
          kDirectionColour);
    }
  }
}

}  // namespace haptoscope::widgets
