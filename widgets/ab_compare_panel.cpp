// A/B comparison panel (issue 7): a second recognition run (B: another method and/or parameter set)
// on the same session, in lockstep with the viewer's run (A). B is a second ViewerModel with its own
// engine worker, so the GUI thread never waits on it (headless renders wait for it to finish). Shows
// both curves (top-1 pose error in mm, or rank of the true object) on one plot, and at the current
// step the per-rank diff of the top-k (objects, rank changes, weight deltas) and the pose-error delta.
// Figure settings: B's method and parameters, the curve, k; the curves' values are written too.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "widgets/ab_compare_series.hpp"
#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {

const ImU32 kColourA = IM_COL32(255, 140, 40, 255);  // A: orange
const ImU32 kColourB = IM_COL32(60, 170, 255, 255);  // B: blue

struct AbState {
  std::unique_ptr<ViewerModel> b;
  std::string started_for;    // session|database|method|params hash of the running B
  std::uint64_t a_truth = 0;  // A's ground_truth_revision B's annotations were last read at
  std::optional<recognition::Method> b_method;
  std::optional<recognition::RecognitionParams> b_params;  // nullopt: A's parameters
  bool requested = false;  // the user pressed Start (GUI); headless starts alone
  AbCurve curve = AbCurve::pose_error;
  int k = 5;
  std::string assignment, error;
};

// B's method when none is chosen: the other static family than A's.
recognition::Method default_b_method(recognition::Method a) {
  return a == recognition::Method::bricpsf ? recognition::Method::batch_ransac_icp
                                           : recognition::Method::bricpsf;
}

std::string key_of(const ViewerModel& a, recognition::Method m, const recognition::RecognitionParams& p) {
  return a.session_path() + "|" + a.database_path() + "|" + recognition::to_string(m) + "|" +
         recognition::params_hash(p);
}

// Starts (or restarts) B when its inputs changed. Opening B loads the session and database once.
void ensure_b(PanelContext& ctx, AbState& s) {
  const ViewerModel& a = ctx.model;
  if (!a.session() || !a.database()) return;
  const recognition::Method m = s.b_method.value_or(default_b_method(a.method()));
  const recognition::RecognitionParams p = s.b_params.value_or(a.params());
  const std::string key = key_of(a, m, p);
  if (s.b && s.started_for == key) return;
  if (!ctx.ui.headless && !s.requested) return;
  s.started_for = key;
  s.b = std::make_unique<ViewerModel>();
  // B shares A's session file in this process: its annotations open read-only behind A's lock, which
  // its log would report on stderr as "being annotated by pid <this one>"; B's failures show in the panel.
  s.b->log().set_echo(false);
  s.b->configure(m, p);
  if (Status st = s.b->open_database(a.database_path()); !st)
    s.error = st.error().message;
  else if (Status so = s.b->open_session(a.session_path()); !so)
    s.error = so.error().message;
  else
    s.error.clear();
}

void draw_curves(PanelContext& ctx, const AbSeries& a, const AbSeries& b, AbCurve curve, int steps) {
  const float font = ImGui::GetFontSize();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kColourA), "A");
  ImGui::SameLine();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kColourB), "B");
  ImGui::SameLine();
  ImGui::TextUnformatted(curve == AbCurve::pose_error ? "top-1 pose error (mm, bounded at 40) vs step"
                                                      : "rank of the true object (1 = top) vs step");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float w = std::max(1.0f, avail.x), h = std::clamp(avail.y * 0.45f, font * 6, font * 18);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##ab_plot", ImVec2(w, h));
  note_item("ab_compare.plot");
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float left = origin.x + font * 3.2f, right = origin.x + w - font * 0.8f;
  const float top = origin.y + font * 0.6f, bottom = origin.y + h - font * 1.6f;
  draw->AddRectFilled(ImVec2(left, top), ImVec2(right, bottom), IM_COL32(28, 30, 34, 255));
  double y_max = curve == AbCurve::pose_error ? 40.0 : 1.0;  // mm bound (METHOD.md §11) / ranks
  if (curve == AbCurve::true_rank)
    for (const AbSeries* s : {&a, &b})
      for (double v : s->values)
        if (std::isfinite(v)) y_max = std::max(y_max, v);
  const double x_max = std::max(1, steps - 1);
  auto px = [&](double step) { return left + static_cast<float>(step / x_max) * (right - left); };
  auto py = [&](double v) {
    return bottom - static_cast<float>(std::clamp(v / y_max, 0.0, 1.0)) * (bottom - top);
  };
  for (int i = 0; i <= 4; ++i) {  // horizontal grid with labels
    const double v = y_max * i / 4.0;
    draw->AddLine(ImVec2(left, py(v)), ImVec2(right, py(v)), IM_COL32(60, 62, 68, 255));
    char label[32];
    std::snprintf(label, sizeof label, curve == AbCurve::pose_error ? "%.0f" : "%.1f", v);
    draw->AddText(ImVec2(origin.x, py(v) - font * 0.5f), IM_COL32(170, 170, 170, 255), label);
  }
  for (int step = 0; step < steps; ++step) {
    char label[16];
    std::snprintf(label, sizeof label, "%d", step);
    draw->AddText(ImVec2(px(step) - font * 0.25f, bottom + font * 0.2f), IM_COL32(170, 170, 170, 255), label);
  }
  const float cursor_x = px(ctx.model.step());
  draw->AddLine(ImVec2(cursor_x, top), ImVec2(cursor_x, bottom), IM_COL32(200, 200, 200, 120));
  const float thickness = 2.0f * ctx.ui.scale, marker = 3.5f * ctx.ui.scale;
  for (const auto& [series, colour] : {std::pair{&a, kColourA}, std::pair{&b, kColourB}}) {
    std::optional<ImVec2> previous;
    for (std::size_t i = 0; i < series->values.size(); ++i) {
      const double v = series->values[i];
      if (!std::isfinite(v)) {  // not published, or the true object is not among the hypotheses
        previous.reset();
        continue;
      }
      const ImVec2 p(px(static_cast<double>(i)), py(v));
      if (previous) draw->AddLine(*previous, p, colour, thickness);
      draw->AddCircleFilled(p, marker, colour);
      previous = p;
    }
  }
}

void draw_b_controls(PanelContext& ctx, AbState& s) {
  const recognition::Method m = s.b_method.value_or(default_b_method(ctx.model.method()));
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 10);
  if (ImGui::BeginCombo("B method", recognition::to_string(m))) {
    for (auto option : {recognition::Method::batch_ransac, recognition::Method::batch_ransac_icp,
                        recognition::Method::bricpsf, recognition::Method::bricpsf_movable})
      if (ImGui::Selectable(recognition::to_string(option), option == m)) s.b_method = option;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  const bool enter =
      ImGui::InputTextWithHint("##b_set", "name=value", &s.assignment, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::SmallButton("Set B parameter") || enter) {
    recognition::RecognitionParams p = s.b_params.value_or(ctx.model.params());
    if (Status st = recognition::set_param(p, s.assignment); !st) {
      s.error = st.error().message;
    } else if (Status valid = recognition::validate(p); !valid) {
      s.error = valid.error().message;
    } else {
      s.b_params = p;
      s.error.clear();
    }
  }
  if (!ctx.ui.headless) {
    ImGui::SameLine();
    if (ImGui::SmallButton(s.b ? "Restart B" : "Start B")) {
      s.requested = true;
      s.started_for.clear();
    }
    note_item("ab_compare.start");
  }
}

void draw_step_diff(PanelContext& ctx, const ViewerModel& b, int k) {
  const auto& sa = ctx.model.current();
  const auto sb = b.snapshot(ctx.model.step());
  if (!sa || !sb) {
    ImGui::TextDisabled("step %d: waiting for %s", ctx.model.step(), !sa ? "A" : "B");
    return;
  }
  const AbStepDiff d = diff_step(*sa, *sb, k, ctx.model.metrics(sa->step), b.metrics(sa->step));
  if (d.pose_error_delta_mm)
    ImGui::Text("step %d: top-1 pose error A %.1f mm, B %.1f mm, delta B-A %+.1f mm", sa->step,
                d.pose_error_a_mm, d.pose_error_b_mm, *d.pose_error_delta_mm);
  else
    ImGui::Text("step %d: no ground truth, no pose errors", sa->step);
  const ImGuiTableFlags flags =
      ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("##topk", 6, flags)) return;
  for (const char* h : {"rank", "A object", "A weight", "B object", "B weight", "A's object in B"})
    ImGui::TableSetupColumn(h);
  ImGui::TableHeadersRow();
  for (const AbRankRow& row : d.rows) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%d", row.rank + 1);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(row.a_object.c_str());
    ImGui::TableNextColumn();
    if (!row.a_object.empty()) ImGui::Text("%.3g", row.a_weight);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(row.b_object.c_str());
    ImGui::TableNextColumn();
    if (!row.b_object.empty()) ImGui::Text("%.3g", row.b_weight);
    ImGui::TableNextColumn();
    if (row.a_object.empty())
      ImGui::TextUnformatted("");
    else if (row.a_object_rank_in_b < 0)
      ImGui::TextUnformatted("absent");
    else
      ImGui::Text("rank %d (%+d), weight %+.3g", row.a_object_rank_in_b + 1,
                  row.a_object_rank_in_b - row.rank, row.a_object_weight_delta);
  }
  ImGui::EndTable();
}

}  // namespace

void draw_ab_compare_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<AbState>("ab_compare");
  if (!ctx.model.session() || !ctx.model.database()) {
    ImGui::TextDisabled("Open a session and a database to compare two runs.");
    return;
  }
  ensure_b(ctx, s);
  if (s.b) {
    if (ctx.ui.headless) s.b->wait_for_run();  // a figure shows finished runs (never in the GUI)
    s.b->poll();
    if (s.b->step() != ctx.model.step()) s.b->set_step(ctx.model.step());  // lockstep
    if (s.a_truth != ctx.model.ground_truth_revision()) {  // B measures against A's edited ground truth
      s.a_truth = ctx.model.ground_truth_revision();
      (void)s.b->reload_annotations();
    }
  }
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kColourA), "A: %s, params %s, %d/%d steps",
                     recognition::to_string(ctx.model.method()),
                     recognition::params_hash(ctx.model.params()).c_str(), ctx.model.published(),
                     ctx.model.steps());
  if (s.b)
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kColourB), "B: %s, params %s, %d/%d steps%s",
                       recognition::to_string(s.b->method()), recognition::params_hash(s.b->params()).c_str(),
                       s.b->published(), s.b->steps(), s.b->engine_running() ? " (running)" : "");
  else
    ImGui::TextDisabled("B: not started (choose its method or parameters, then Start B)");
  draw_b_controls(ctx, s);
  if (!s.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", s.error.c_str());
  int curve = static_cast<int>(s.curve);
  ImGui::RadioButton("pose error", &curve, 0);
  ImGui::SameLine();
  ImGui::RadioButton("rank of the true object", &curve, 1);
  s.curve = static_cast<AbCurve>(curve);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5);
  ImGui::SliderInt("top-k", &s.k, 1, 20);

  const AbSeries a = ab_series(ctx.model, s.curve);
  const AbSeries b = s.b ? ab_series(*s.b, s.curve) : AbSeries{};
  draw_curves(ctx, a, b, s.curve, ctx.model.steps());
  if (s.b) draw_step_diff(ctx, *s.b, s.k);
}

nlohmann::json save_ab_compare_settings(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<AbState>("ab_compare");
  nlohmann::json j;
  j["b_method"] = recognition::to_string(s.b_method.value_or(default_b_method(ctx.model.method())));
  j["b_params"] = nlohmann::json::parse(recognition::params_to_json(s.b_params.value_or(ctx.model.params())));
  j["curve"] = s.curve == AbCurve::pose_error ? "pose_error" : "true_rank";
  j["k"] = s.k;
  auto values = [](const AbSeries& series) {  // NaN (not published / absent) as null
    nlohmann::json out = nlohmann::json::array();
    for (double v : series.values) out.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
    return out;
  };
  j["curves"] = {{"a", values(ab_series(ctx.model, s.curve))},
                 {"b", s.b ? values(ab_series(*s.b, s.curve)) : nlohmann::json::array()}};
  return j;
}

void load_ab_compare_settings(PanelContext& ctx, const nlohmann::json& j) {
  auto& s = ctx.ui.panel_state<AbState>("ab_compare");
  if (!j.is_object()) return;
  if (j.contains("b_method") && j["b_method"].is_string()) {
    recognition::Method m{};
    if (recognition::parse_method(j["b_method"].get<std::string>(), m)) s.b_method = m;
  }
  if (j.contains("b_params") && j["b_params"].is_object()) {
    auto p = recognition::params_from_json(j["b_params"].dump(), "panel_settings.ab_compare.b_params");
    if (p)
      s.b_params = *p;
    else
      s.error = p.error().message;
  }
  if (j.contains("curve") && j["curve"].is_string())
    s.curve = j["curve"] == "true_rank" ? AbCurve::true_rank : AbCurve::pose_error;
  if (j.contains("k") && j["k"].is_number_integer()) s.k = std::clamp(j["k"].get<int>(), 1, 20);
}

}  // namespace haptoscope::widgets
