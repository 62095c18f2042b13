// Tactile Images panel: each sensor's image of the current step as a heatmap of foam compression in
// mm (Eq 3.1: compression = z_max e_j / e_max on the rising part), a colour bar with the
// contact-threshold level, in-contact sensels outlined, and a hover readout (signal, height z*_j,
// contact state). Pads not used for contact (underwater preset) are marked.

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/sensor/sensor_model.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/colormap.hpp"
#include "widgets/colour_bar_labels.hpp"
#include "widgets/heatmap_texture.hpp"
#include "widgets/panel.hpp"
#include "widgets/tactile_annotations.hpp"
#include "widgets/tactile_edges_overlay.hpp"

namespace haptoscope::widgets {

namespace {

ImU32 to_imgui(const Rgb& c) { return IM_COL32(c[0], c[1], c[2], 255); }

// Where the last frame drew each pad's heatmap (image pixels, top-left origin), for figure recipes:
// a figure says which pixels show which sensel (tests read the heatmap back through it).
struct DrawnPad {
  int sensor_id = 0;
  int rows = 0, cols = 0;
  float x = 0, y = 0, cell = 0;  // top-left corner and sensel size
};

struct TactilePanelState {
  std::vector<DrawnPad> drawn;
  float bar_width = 0;                                      // the colour bar's width in the last frame
  std::vector<BarLabel> bar_labels;                         // its tick labels
  std::map<int, std::unique_ptr<HeatmapTexture>> heatmaps;  // by sensor id
};

struct SenselReading {
  double signal = 0.0;       // calibrated e_j
  double compression = 0.0;  // m, clamped to the foam thickness
  double height = 0.0;       // z*_j (Eq 3.1), m
  bool contact = false;      // e_j > contact_threshold * e_max
};

SenselReading read_sensel(const sensor::SensorLayout& layout, const sensor::TactileImage& image, int j,
                          double contact_threshold) {
  SenselReading r;
  r.signal = sensor::calibrated_signal(layout, image, j);
  const double share = std::clamp(r.signal / layout.e_max, 0.0, 1.0);
  r.compression = layout.foam_thickness * share;
  r.height = layout.foam_thickness * (layout.e_max - r.signal) / layout.e_max;  // Eq 3.1
  r.contact = r.signal > contact_threshold * layout.e_max;
  return r;
}

// The colour bar: 0 .. foam thickness in mm, with the contact threshold as a white line; tick labels
// as many as fit the width (colour_bar_labels.hpp), the caption wrapped below them. Returns the labels
// drawn (x from the bar's left edge), for the figure recipe.
std::vector<BarLabel> draw_colour_bar(double foam_mm, double threshold_mm, float width) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float h = ImGui::GetFontSize() * 0.8f;
  constexpr int kSegments = 48;
  for (int i = 0; i < kSegments; ++i) {
    const float x0 = p.x + width * i / kSegments, x1 = p.x + width * (i + 1) / kSegments;
    dl->AddRectFilled(ImVec2(x0, p.y), ImVec2(x1 + 1, p.y + h), to_imgui(viridis((i + 0.5) / kSegments)));
  }
  const float tx = p.x + static_cast<float>(width * threshold_mm / foam_mm);
  dl->AddLine(ImVec2(tx, p.y - 2), ImVec2(tx, p.y + h + 2), IM_COL32(255, 255, 255, 255), 2.0f);
  ImGui::Dummy(ImVec2(width, h));
  const auto labels = colour_bar_labels(foam_mm, width, ImGui::GetFontSize(), [](const std::string& t) {
    return ImGui::CalcTextSize(t.c_str()).x;
  });
  const float y = ImGui::GetCursorScreenPos().y;
  for (const BarLabel& l : labels) {
    dl->AddLine(ImVec2(p.x + static_cast<float>(width * l.value_mm / foam_mm), p.y + h),
                ImVec2(p.x + static_cast<float>(width * l.value_mm / foam_mm), p.y + h + 3),
                ImGui::GetColorU32(ImGuiCol_Text));
    dl->AddText(ImVec2(p.x + l.x0, y + 2), ImGui::GetColorU32(ImGuiCol_Text), l.text.c_str());
  }
  ImGui::Dummy(ImVec2(width, ImGui::GetTextLineHeight() + 2));
  // The caption in two pieces, side by side when they fit (a piece never breaks inside a number).
  char threshold[64];
  std::snprintf(threshold, sizeof(threshold), "white: contact threshold %.2f mm", threshold_mm);
  const char* what = "compression (mm);";
  ImGui::TextDisabled("%s", what);
  if (ImGui::CalcTextSize(what).x + ImGui::GetStyle().ItemSpacing.x + ImGui::CalcTextSize(threshold).x <=
      width)
    ImGui::SameLine();
  ImGui::TextDisabled("%s", threshold);
  return labels;
}

std::string pad_title(const sensor::SensorLayout& layout) {
  return layout.name + (layout.used_for_contact ? "" : " (free space only)");
}

// One pad's heatmap, a texture (heatmap_texture.hpp: re-made only when the image, the threshold or the
// layout changed), with the hover readout and the hovered sensel's frame drawn over it.
void draw_heatmap(const sensor::SensorLayout& layout, const sensor::TactileImage& image,
                  double contact_threshold, float cell, float scale, HeatmapTexture& texture) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = cell * layout.cols, h = cell * layout.rows;
  ImGui::InvisibleButton(("##pad" + std::to_string(layout.id)).c_str(),
                         ImVec2(std::max(1.0f, w), std::max(1.0f, h)));
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const int n = std::min(layout.rows * layout.cols, static_cast<int>(image.signals.size()));
  HeatmapInput in;
  in.x = p.x;
  in.y = p.y;
  in.cell = cell;
  in.rows = layout.rows;
  in.cols = layout.cols;
  in.outline_width = std::max(1.0f, scale);
  in.fill.resize(static_cast<std::size_t>(std::max(0, n)));
  in.outlined.resize(in.fill.size());
  for (int j = 0; j < n; ++j) {
    const SenselReading r = read_sensel(layout, image, j, contact_threshold);
    in.fill[static_cast<std::size_t>(j)] = to_imgui(viridis(r.compression / layout.foam_thickness));
    in.outlined[static_cast<std::size_t>(j)] = r.contact;
  }
  texture.draw(dl, in);
  if (hovered) {
    const int col = static_cast<int>((mouse.x - p.x) / cell), row = static_cast<int>((mouse.y - p.y) / cell);
    const int j = row * layout.cols + col;
    if (col >= 0 && col < layout.cols && row >= 0 && row < layout.rows && j < n) {
      const SenselReading r = read_sensel(layout, image, j, contact_threshold);
      const ImVec2 a(p.x + col * cell, p.y + row * cell), b(a.x + cell, a.y + cell);
      ImGui::SetTooltip(
          "%s sensel %d (row %d, col %d)\nsignal e = %.3f (e_max %.2f)\ncompression %.2f mm, height "
          "z* = %.2f mm (Eq 3.1)\n%s",
          layout.name.c_str(), j, row, col, r.signal, layout.e_max, 1000.0 * r.compression, 1000.0 * r.height,
          r.contact ? "in contact" : "no contact");
      dl->AddRect(a, b, IM_COL32(255, 80, 60, 255), 0.0f, 0, 2.0f * scale);
    }
  }
  dl->AddRect(p, ImVec2(p.x + w, p.y + h), IM_COL32(90, 90, 90, 255));
}

}  // namespace

void draw_tactile_panel(PanelContext& ctx) {
  auto& state = ctx.ui.panel_state<TactilePanelState>("tactile");
  state.drawn.clear();
  const session::Session* s = ctx.model.session();
  if (!s || s->steps.empty()) {
    ImGui::TextDisabled("no session open");
    return;
  }
  const session::Step& step =
      s->steps[static_cast<std::size_t>(std::clamp(ctx.model.step(), 0, ctx.model.steps() - 1))];
  const double threshold = ctx.model.params().contact_threshold;
  double foam_mm = 4.0;
  if (!s->sensors.empty()) foam_mm = 1000.0 * s->sensors.front().foam_thickness;
  const float avail = ImGui::GetContentRegionAvail().x;
  state.bar_width = std::max(1.0f, avail);
  state.bar_labels = draw_colour_bar(foam_mm, threshold * foam_mm, state.bar_width);
  ImGui::Text("step %d: %s, %zu images%s", step.index, step.action.c_str(), step.images.size(),
              step.valid ? "" : " (invalid step)");
  ImGui::SameLine();
  draw_tactile_edges_toggle(ctx);
  draw_tactile_annotation_toggle(ctx);
  ImGui::Separator();

  // Cells sized so that the pads fill the width: as many pads per row (at most 6) as fit with their
  // name above them (a name wider than its pad widens the column), the rest on further rows.
  int max_cols = 1, max_rows = 1;
  float name_width = 0.0f;
  for (const auto& l : s->sensors) {
    max_cols = std::max(max_cols, l.cols);
    max_rows = std::max(max_rows, l.rows);
    name_width = std::max(name_width, ImGui::CalcTextSize(pad_title(l).c_str()).x);
  }
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  int per_row = std::clamp(static_cast<int>(step.images.size()), 1, 6);
  const auto cell_for = [&](int n) { return (avail - spacing * n) / static_cast<float>(n * max_cols); };
  while (per_row > 1 &&
         per_row * std::max(name_width, cell_for(per_row) * max_cols) + spacing * (per_row - 1) > avail)
    --per_row;
  float cell = cell_for(per_row);
  const float avail_h = ImGui::GetContentRegionAvail().y;
  const int rows_of_pads = (static_cast<int>(step.images.size()) + per_row - 1) / per_row;
  if (rows_of_pads > 0)
    cell = std::min(cell, (avail_h / rows_of_pads - ImGui::GetTextLineHeightWithSpacing() * 1.5f) / max_rows);
  cell = std::max(cell, 2.0f);

  int shown = 0;
  for (const auto& image : step.images) {
    const sensor::SensorLayout* layout = nullptr;
    for (const auto& l : s->sensors)
      if (l.id == image.sensor_id) layout = &l;
    if (!layout) continue;
    if (shown % per_row != 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::TextUnformatted(pad_title(*layout).c_str());
    const ImVec2 corner = ImGui::GetCursorScreenPos();
    state.drawn.push_back({layout->id, layout->rows, layout->cols, corner.x, corner.y, cell});
    auto& heatmap = state.heatmaps[layout->id];
    if (!heatmap) heatmap = std::make_unique<HeatmapTexture>();
    draw_heatmap(*layout, image, threshold, cell, ctx.ui.scale, *heatmap);
    annotate_tactile_pad(ctx, *layout, step.index, corner, cell);  // masks, image labels
    draw_tactile_edges(ctx, *layout, image, corner, cell);
    ImGui::EndGroup();
    ++shown;
  }
}

nlohmann::json save_tactile_settings(PanelContext& ctx) {
  nlohmann::json pads = nlohmann::json::array();
  for (const DrawnPad& p : ctx.ui.panel_state<TactilePanelState>("tactile").drawn)
    pads.push_back({{"sensor", p.sensor_id},
                    {"rows", p.rows},
                    {"cols", p.cols},
                    {"origin", {p.x, p.y}},
                    {"cell", p.cell}});
  const auto& state = ctx.ui.panel_state<TactilePanelState>("tactile");
  nlohmann::json labels = nlohmann::json::array();
  for (const BarLabel& l : state.bar_labels) labels.push_back({{"text", l.text}, {"x", {l.x0, l.x1}}});
  // pads, colour_bar: what was drawn (not restored); edges, masking: the toggles in the panel's header.
  return {{"pads", pads},
          {"colour_bar", {{"width", state.bar_width}, {"labels", labels}}},
          {"edges", tactile_edges_shown(ctx)},
          {"masking", annotation_modes(ctx.ui).masking}};
}

void load_tactile_settings(PanelContext& ctx, const nlohmann::json& j) {
  if (j.contains("edges") && j["edges"].is_boolean()) set_tactile_edges_shown(ctx, j["edges"].get<bool>());
  if (j.contains("masking") && j["masking"].is_boolean())
    annotation_modes(ctx.ui).masking = j["masking"].get<bool>();
}

}  // namespace haptoscope::widgets
