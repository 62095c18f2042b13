#include "widgets/lineage_view.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

namespace haptoscope::widgets {

namespace {

// Tableau 10: distinct colours for the objects of the river.
ImU32 object_colour(int object) {
  static constexpr std::array<std::array<int, 3>, 10> kColours = {{{78, 121, 167},
                                                                   {242, 142, 43},
                                                                   {225, 87, 89},
                                                                   {118, 183, 178},
                                                                   {89, 161, 79},
                                                                   {237, 201, 72},
                                                                   {176, 122, 161},
                                                                   {255, 157, 167},
                                                                   {156, 117, 95},
                                                                   {186, 176, 172}}};
  const auto& c = kColours[static_cast<std::size_t>(std::max(object, 0)) % kColours.size()];
  return IM_COL32(c[0], c[1], c[2], 255);
}

// The object's colour with a per-id brightness (0.6 .. 1.2), so that bands of one object stay apart.
ImU32 band_colour(int object, std::int64_t id, int alpha) {
  const ImU32 c = object_colour(object);
  const double shade =
      0.6 + 0.6 * static_cast<double>((static_cast<std::uint64_t>(id) * 2654435761u) % 97) / 96.0;
  const auto channel = [&](int shift) {
    return static_cast<int>(std::min(255.0, ((c >> shift) & 0xFF) * shade));
  };
  return IM_COL32(channel(IM_COL32_R_SHIFT), channel(IM_COL32_G_SHIFT), channel(IM_COL32_B_SHIFT), alpha);
}

constexpr ImU32 kPlotBackground = IM_COL32(28, 30, 36, 255);

}  // namespace

Lineage build_lineage(const ViewerModel& model, int k) {
  Lineage out;
  out.steps = model.steps();
  out.k = std::max(1, k);
  std::map<std::int64_t, std::size_t> band_of;  // id -> index in out.bands
  for (int step = 0; step < out.steps; ++step) {
    const auto snap = model.snapshot(step);
    if (!snap) continue;
    const std::size_t rows = std::min<std::size_t>(snap->hypotheses.size(), static_cast<std::size_t>(out.k));
    for (std::size_t rank = 0; rank < rows; ++rank) {
      const recognition::Hypothesis& h = snap->hypotheses[rank].hypothesis;
      auto [it, fresh] = band_of.try_emplace(h.id, out.bands.size());
      if (fresh) {
        LineageBand band;
        band.id = h.id;
        band.object = h.object;
        band.object_name = rank < snap->object_names.size() ? snap->object_names[rank] : std::string("?");
        band.origin_step = h.origin_step;
        out.bands.push_back(std::move(band));
      }
      out.bands[it->second].points.push_back({step, static_cast<int>(rank), h.evaluation.weight});
    }
  }
  return out;
}

void draw_lineage(PanelContext& ctx, LineageViewState& state, int k, float width, float height) {
  const auto first = ctx.model.snapshot(0);
  if (state.built_published != ctx.model.published() || state.built_k != k ||
      state.built_first != first.get() || state.built_steps != ctx.model.steps()) {
    state.lineage = build_lineage(ctx.model, k);
    state.built_published = ctx.model.published();
    state.built_k = k;
    state.built_first = first.get();
    state.built_steps = ctx.model.steps();
  }
  const Lineage& river = state.lineage;
  const float font = ImGui::GetFontSize();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  width = std::floor(width);
  height = std::floor(height);
  if (width < font * 6 || height < font * 4 || river.steps <= 0) {
    state.plot_rect = {0, 0, 0, 0};
    return;
  }
  ImGui::InvisibleButton("##lineage", ImVec2(width, height));  // takes the mouse: the window does not move
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 lo(origin.x + font * 2.2f, origin.y + font * 1.5f);  // legend above, ranks on the left
  const ImVec2 hi(origin.x + width - font * 0.5f, origin.y + height - font * 1.4f);
  if (hi.x - lo.x < font * 2 || hi.y - lo.y < font * 2) return;
  state.plot_rect = {lo.x, lo.y, hi.x - lo.x, hi.y - lo.y};
  dl->AddRectFilled(lo, hi, kPlotBackground);
  const float col = (hi.x - lo.x) / static_cast<float>(river.steps);
  const float row = (hi.y - lo.y) / static_cast<float>(river.k);
  const auto x_of = [&](int step) { return lo.x + (static_cast<float>(step) + 0.5f) * col; };
  const auto y_of = [&](int rank) { return lo.y + (static_cast<float>(rank) + 0.5f) * row; };
  const float thickness = std::max(1.0f, std::min(row * 0.3f, font * 0.4f));
  const float plateau = std::max(0.5f, col * 0.22f);  // half-width of a band's plateau at its step
  const float below = hi.y + row;                     // where a band leaves the top-k (clipped)

  // Legend: one swatch per object of the river, in order of first appearance.
  std::vector<int> objects;
  for (const LineageBand& band : river.bands)
    if (std::find(objects.begin(), objects.end(), band.object) == objects.end())
      objects.push_back(band.object);
  float legend_x = lo.x;
  for (int object : objects) {
    const auto band = std::find_if(river.bands.begin(), river.bands.end(),
                                   [&](const LineageBand& b) { return b.object == object; });
    const float text_w = ImGui::CalcTextSize(band->object_name.c_str()).x;
    if (legend_x + font * 1.2f + text_w > hi.x) break;
    dl->AddRectFilled(ImVec2(legend_x, origin.y + font * 0.3f),
                      ImVec2(legend_x + font * 0.8f, origin.y + font * 1.0f), object_colour(object));
    dl->AddText(ImVec2(legend_x + font * 1.0f, origin.y + font * 0.15f), IM_COL32(200, 200, 200, 255),
                band->object_name.c_str());
    legend_x += font * 2.0f + text_w;
  }

  // Axes: ranks on the left, steps below, the current step marked under the axis.
  char label[32];
  const int rank_every = std::max(1, static_cast<int>(std::ceil(font * 1.1f / row)));
  for (int r = 0; r < river.k; r += rank_every) {
    std::snprintf(label, sizeof(label), "%d", r + 1);
    dl->AddText(ImVec2(origin.x + font * 0.2f, y_of(r) - font * 0.5f), IM_COL32(170, 170, 170, 255), label);
  }
  const int step_every = std::max(1, static_cast<int>(std::ceil(font * 2.0f / col)));
  for (int s = 0; s < river.steps; s += step_every) {
    std::snprintf(label, sizeof(label), "%d", s);
    dl->AddText(ImVec2(x_of(s) - font * 0.3f, hi.y + font * 0.25f), IM_COL32(170, 170, 170, 255), label);
  }
  const float cx = x_of(ctx.model.step());
  dl->AddTriangleFilled(ImVec2(cx, hi.y + 1), ImVec2(cx - font * 0.35f, hi.y + font * 0.45f),
                        ImVec2(cx + font * 0.35f, hi.y + font * 0.45f), IM_COL32(255, 140, 40, 255));

  // The bands; the selected one last, outlined.
  dl->PushClipRect(lo, hi, true);
  const auto draw_band = [&](const LineageBand& band, ImU32 colour, ImU32 faint, float t) {
    const auto& pts = band.points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const float x = x_of(pts[i].step), y = y_of(pts[i].rank);
      const bool entered = i == 0 ? band.origin_step >= 0 && band.origin_step < pts[i].step
                                  : pts[i - 1].step != pts[i].step - 1;
      if (entered) dl->AddLine(ImVec2(x - 0.5f * col, below), ImVec2(x - plateau, y), faint, 0.5f * t);
      dl->AddLine(ImVec2(x - plateau, y), ImVec2(x + plateau, y), colour, t);
      const bool continues = i + 1 < pts.size() && pts[i + 1].step == pts[i].step + 1;
      if (continues)
        dl->AddLine(ImVec2(x + plateau, y), ImVec2(x_of(pts[i + 1].step) - plateau, y_of(pts[i + 1].rank)),
                    colour, t);
      else if (pts[i].step + 1 < river.steps && ctx.model.snapshot(pts[i].step + 1))
        dl->AddLine(ImVec2(x + plateau, y), ImVec2(x + 0.5f * col, below), faint,
                    0.5f * t);  // left the top-k
    }
  };
  const LineageBand* selected = nullptr;
  for (const LineageBand& band : river.bands) {
    if (band.id == ctx.model.selected_id()) selected = &band;
    draw_band(band, band_colour(band.object, band.id, 255), band_colour(band.object, band.id, 110),
              thickness);
  }
  if (selected) {
    const ImU32 white = IM_COL32(255, 255, 255, 255);
    draw_band(*selected, white, white, thickness + 4.0f * ctx.ui.scale);
    draw_band(*selected, band_colour(selected->object, selected->id, 255),
              band_colour(selected->object, selected->id, 255), thickness);
  }
  dl->PopClipRect();

  // Hover names the band at the cell under the mouse; click goes to its step and selects it.
  if (!hovered) return;
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (m.x < lo.x || m.x >= hi.x || m.y < lo.y || m.y >= hi.y) return;
  const int step = std::clamp(static_cast<int>((m.x - lo.x) / col), 0, river.steps - 1);
  const int rank = std::clamp(static_cast<int>((m.y - lo.y) / row), 0, river.k - 1);
  for (const LineageBand& band : river.bands)
    for (const LineagePoint& p : band.points)
      if (p.step == step && p.rank == rank) {
        ImGui::SetTooltip(
            "%s (hypothesis %lld)\nrank %d at step %d, weight %.3g\nclick: go to step %d and select it",
            band.object_name.c_str(), static_cast<long long>(band.id), rank + 1, step, p.weight, step);
        if (clicked) {
          ctx.model.set_step(step);
          ctx.model.select_hypothesis(band.id);
        }
        return;
      }
}

}  // namespace haptoscope::widgets
