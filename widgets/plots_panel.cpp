// Plots panel: rank of the true object, top-1 weight and pose error vs step, each a small chart with
// the current step marked; hover reads a value, click jumps to the step.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/engine/metrics.hpp"
#include "widgets/panel.hpp"
#include "widgets/plot_series.hpp"

namespace haptoscope::widgets {

namespace {

struct Chart {
  const char* title;
  const std::vector<double>* values;
  double y_min, y_max;
  bool inverted;  // rank: 1 at the top
  const char* format;
};

void draw_chart(PanelContext& ctx, const Chart& chart, const std::vector<double>& steps, int total_steps,
                float height) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();
  ImGui::TextUnformatted(chart.title);
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(1.0f, ImGui::GetContentRegionAvail().x);
  const float left = font * 3.0f, bottom = font * 1.1f;
  const ImVec2 a(p.x + left, p.y), b(p.x + w - font * 0.5f, p.y + std::max(height, font * 2) - bottom);
  ImGui::InvisibleButton(chart.title, ImVec2(w, std::max(1.0f, std::max(height, font * 2))));
  const bool hovered = ImGui::IsItemHovered();
  dl->AddRectFilled(a, b, IM_COL32(30, 32, 36, 255));
  dl->AddRect(a, b, IM_COL32(90, 90, 90, 255));
  const int last = std::max(1, total_steps - 1);
  auto x_of = [&](double step) { return a.x + static_cast<float>((b.x - a.x) * step / last); };
  const double span = chart.y_max > chart.y_min ? chart.y_max - chart.y_min : 1.0;
  auto y_of = [&](double v) {
    double t = (v - chart.y_min) / span;
    t = std::clamp(t, 0.0, 1.0);
    if (chart.inverted) t = 1.0 - t;
    return b.y - static_cast<float>((b.y - a.y) * t);
  };
  char label[32];
  std::snprintf(label, sizeof(label), chart.format, chart.inverted ? chart.y_min : chart.y_max);
  dl->AddText(ImVec2(p.x, a.y), IM_COL32(170, 170, 170, 255), label);
  std::snprintf(label, sizeof(label), chart.format, chart.inverted ? chart.y_max : chart.y_min);
  dl->AddText(ImVec2(p.x, b.y - font), IM_COL32(170, 170, 170, 255), label);
  // Step axis: first and last step under the chart.
  std::snprintf(label, sizeof(label), "%d", 0);
  dl->AddText(ImVec2(a.x, b.y), IM_COL32(170, 170, 170, 255), label);
  std::snprintf(label, sizeof(label), "step %d", last);
  dl->AddText(ImVec2(b.x - ImGui::CalcTextSize(label).x, b.y), IM_COL32(170, 170, 170, 255), label);
  // Current step.
  const float cx = x_of(ctx.model.step());
  dl->AddLine(ImVec2(cx, a.y), ImVec2(cx, b.y), IM_COL32(255, 120, 40, 255), std::max(1.0f, ctx.ui.scale));
  // The series: segments between consecutive finite values, a dot per value.
  const auto& v = *chart.values;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) continue;
    const ImVec2 q(x_of(steps[i]), y_of(v[i]));
    if (i > 0 && std::isfinite(v[i - 1]))
      dl->AddLine(ImVec2(x_of(steps[i - 1]), y_of(v[i - 1])), q, IM_COL32(90, 170, 255, 255),
                  1.5f * ctx.ui.scale);
    dl->AddCircleFilled(q, 2.5f * ctx.ui.scale, IM_COL32(90, 170, 255, 255));
  }
  if (hovered && !v.empty()) {
    const float mx = ImGui::GetIO().MousePos.x;
    const int step = std::clamp(static_cast<int>(std::lround((mx - a.x) / (b.x - a.x) * last)), 0, last);
    if (step < static_cast<int>(v.size())) {
      std::snprintf(label, sizeof(label), chart.format, v[static_cast<std::size_t>(step)]);
      ImGui::SetTooltip("step %d: %s", step, std::isfinite(v[static_cast<std::size_t>(step)]) ? label : "-");
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) ctx.model.set_step(step);
  }
}

}  // namespace

void draw_plots_panel(PanelContext& ctx) {
  if (!ctx.model.session()) {
    ImGui::TextDisabled("no session open");
    return;
  }
  const PlotSeries s = plot_series(ctx.model);
  if (s.step.empty()) {
    ImGui::TextDisabled(ctx.model.database() ? "no steps computed yet" : "no results: open a database");
    return;
  }
  double max_rank = 5.0, max_weight = 0.0;  // ranks 1..5 at least
  for (double r : s.true_rank)
    if (std::isfinite(r)) max_rank = std::max(max_rank, r);
  for (double w : s.top1_weight) max_weight = std::max(max_weight, w);
  const bool has_truth = ctx.model.ground_truth() != nullptr;  // annotated or recorded
  const int charts = has_truth ? 3 : 1;
  const float line = ImGui::GetTextLineHeightWithSpacing();
  const float height =
      (ImGui::GetContentRegionAvail().y - charts * (line + ImGui::GetStyle().ItemSpacing.y)) / charts;
  const int total = ctx.model.steps();
  if (has_truth)
    draw_chart(ctx,
               {"rank of the true object (blank: not among the hypotheses)", &s.true_rank, 1.0, max_rank,
                true, "%.0f"},
               s.step, total, height);
  draw_chart(
      ctx,
      {"top-1 weight (Eq 5.1)", &s.top1_weight, 0.0, max_weight > 0 ? max_weight * 1.05 : 1.0, false, "%.3g"},
      s.step, total, height);
  if (has_truth)
    draw_chart(ctx,
               {"top-1 pose error, mm (bounded at 40 mm, METHOD.md §11)", &s.pose_error_mm, 0.0,
                1000.0 * engine::kPoseErrorBound, false, "%.1f"},
               s.step, total, height);
}

}  // namespace haptoscope::widgets
